#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

namespace conav::clients {

/// One camera frame as the pilot's screen shows it.
struct ScreenFrame {
  std::uint64_t number = 0;    ///< The station's count of frames received: larger is newer.
  double image_stamp_s = 0.0;  ///< The image's capture time (the robot's clock, Unix s).
  std::string jpeg;
};

/// The newest frame only (latest wins): a frame nobody has taken yet is replaced by the next,
/// never queued behind it. Thread-safe; `on_new` (set before frames come) runs on the
/// putting thread after each put, to wake whoever shows frames.
class LatestFrame {
 public:
  void set_on_new(std::function<void()> on_new) { on_new_ = std::move(on_new); }

  void put(std::shared_ptr<const ScreenFrame> frame) {
    {
      const std::lock_guard lock(mutex_);
      frame_ = std::move(frame);
    }
    if (on_new_) on_new_();
  }
  std::shared_ptr<const ScreenFrame> get() const {
    const std::lock_guard lock(mutex_);
    return frame_;
  }

 private:
  mutable std::mutex mutex_;
  std::shared_ptr<const ScreenFrame> frame_;
  std::function<void()> on_new_;
};

}  // namespace conav::clients
