#pragma once

#include <optional>

namespace conav {

/// The smallest value seen over the last one to two windows of time, in O(1) space: values go
/// into the current bucket; a bucket older than `window` becomes the previous one and the
/// one before that is forgotten. The estimators of link delay use it: the fastest sample is
/// the one with the least queueing in it, and forgetting old buckets lets the estimate follow
/// a route that became slower for good. Time is any monotonic number of seconds.
template <class T>
class WindowedMin {
 public:
  explicit WindowedMin(double window_s) : window_s_(window_s) {}

  void add(double now_s, const T& value, double key) {
    if (!current_ || now_s - current_start_ >= window_s_) {
      // A current bucket older than two windows is too old to be the previous one.
      previous_ = now_s - current_start_ < 2.0 * window_s_ ? current_ : std::nullopt;
      current_.reset();
      current_start_ = now_s;
    }
    if (!current_ || key < current_->key) current_ = Entry{key, value};
  }
  /// The value with the smallest key in the current and the previous bucket.
  std::optional<T> best() const {
    if (!current_) return previous_ ? std::optional<T>(previous_->value) : std::nullopt;
    if (previous_ && previous_->key < current_->key) return previous_->value;
    return current_->value;
  }
  void reset() {
    current_.reset();
    previous_.reset();
  }

 private:
  struct Entry {
    double key;
    T value;
  };
  double window_s_;
  double current_start_ = 0.0;
  std::optional<Entry> current_;
  std::optional<Entry> previous_;
};

}  // namespace conav
