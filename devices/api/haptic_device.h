#pragma once

#include <chrono>
#include <optional>

#include <Eigen/Core>

namespace conav::devices {

/// One stylus sample in the device's frame (metres from its centre): x forward (away from the
/// pilot), y left, z up; `button` is the stylus's first button.
struct StylusSample {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  bool button = false;
  std::chrono::steady_clock::time_point stamp;
};

/// A haptic device (a Geomagic Touch, a simulator). Thread-safe: the station samples it on
/// one thread and renders force on another, at the device's rate.
class HapticDevice {
 public:
  virtual ~HapticDevice() = default;
  virtual std::optional<StylusSample> latest_sample() = 0;
  /// The latest sample once one newer than `after` (its stamp) has come, or nothing after
  /// `timeout`: the station renders force on each sample, as the device's servo loop asks.
  virtual std::optional<StylusSample> wait_for_sample(std::chrono::steady_clock::time_point after,
                                                      std::chrono::milliseconds timeout) = 0;
  /// The force to render on the stylus, device frame (N); holds until the next command.
  virtual void command_force(const Eigen::Vector3d& force_n) = 0;
};

}  // namespace conav::devices
