#pragma once

#include <atomic>
#include <chrono>

namespace conav::session {

using TimePoint = std::chrono::steady_clock::time_point;

/// Where sessions get the time from (timeouts, stamps), so tests can drive it.
class Clock {
 public:
  virtual ~Clock() = default;
  virtual TimePoint now() const = 0;
};

class SteadyClock final : public Clock {
 public:
  TimePoint now() const override { return std::chrono::steady_clock::now(); }
};

/// A clock that moves only when told to.
class ManualClock final : public Clock {
 public:
  TimePoint now() const override { return TimePoint(std::chrono::nanoseconds(ns_.load())); }
  void advance(std::chrono::nanoseconds d) { ns_ += d.count(); }

 private:
  std::atomic<long long> ns_{1'000'000'000};
};

}  // namespace conav::session
