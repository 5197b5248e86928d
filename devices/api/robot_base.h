#pragma once

#include <chrono>
#include <cstdint>
#include <optional>

#include "server/core/geometry/pose2.h"

namespace conav::devices {

using DeviceTime = std::chrono::steady_clock::time_point;

/// Odometry as the base reports it, in the base's own odom frame (a LIMO's starts at 0, 0, 0
/// when it boots): metres, radians, m/s, rad/s.
struct Odometry {
  geometry::Pose2 pose;
  double speed_mps = 0.0;
  double yaw_rate_radps = 0.0;
  DeviceTime stamp;
  /// How many times the pose jumped on purpose (a localizer's relocalization); 0 for a base's
  /// own odometry, which never does.
  std::uint64_t relocalizations = 0;
};

/// A mobile base (an AgileX LIMO, a wheelchair, a simulator). Implementations are
/// thread-safe: the client reads odometry and commands twists from different threads.
class RobotBase {
 public:
  virtual ~RobotBase() = default;
  /// The latest odometry, or nothing before the first.
  virtual std::optional<Odometry> latest_odometry() = 0;
  /// Commands a twist; it holds until the next command. Callable at any rate.
  virtual void command_twist(double speed_mps, double yaw_rate_radps) = 0;
};

}  // namespace conav::devices
