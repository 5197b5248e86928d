#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>

#include "devices/api/haptic_device.h"

namespace conav::devices {

/// The latest stylus sample, and a way to wait for the next one: how a device's receiving
/// thread hands samples to the station's render loop, which renders on each sample.
class SampleSignal {
 public:
  void publish(const StylusSample& sample) {
    {
      const std::lock_guard lock(mutex_);
      latest_ = sample;
    }
    changed_.notify_all();
  }
  std::optional<StylusSample> latest() const {
    const std::lock_guard lock(mutex_);
    return latest_;
  }
  /// The latest sample once one newer than `after` is there, or nothing after `timeout`.
  std::optional<StylusSample> wait_newer(std::chrono::steady_clock::time_point after,
                                         std::chrono::milliseconds timeout) const {
    std::unique_lock lock(mutex_);
    const bool fresh =
        changed_.wait_for(lock, timeout, [&] { return latest_ && latest_->stamp > after; });
    return fresh ? latest_ : std::nullopt;
  }

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::optional<StylusSample> latest_;
};

}  // namespace conav::devices
