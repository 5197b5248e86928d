#pragma once

#include <chrono>
#include <optional>

#include "devices/api/robot_base.h"

namespace conav::devices::dds {

/// A transform as conav-robot keeps it: the child frame's pose in the parent frame, and when
/// it arrived (on the steady clock; a static transform never ages).
struct TimedTransform {
  geometry::Pose2 pose;
  DeviceTime received;
  bool is_static = false;
};

/// The pose TF localization gives (REP 105): map -> base_link = (map -> odom) o (odom ->
/// base_link), with the base's odometry's speed and yaw rate, and a stamp the base hold
/// judges staleness by: odom -> base_link's arrival, or, once map -> odom is older than
/// `map_timeout` (localization has stopped), map -> odom's (so the pose is stale whatever the
/// odometry does). Nothing before both transforms and the odometry have come.
std::optional<Odometry> localized(const std::optional<TimedTransform>& map_odom,
                                  const std::optional<TimedTransform>& odom_base,
                                  const std::optional<Odometry>& odometry, DeviceTime now,
                                  std::chrono::milliseconds map_timeout);

/// How far map -> odom moved from `before` to `after` (m, rad): a relocalization when large.
std::pair<double, double> transform_jump(const geometry::Pose2& before,
                                         const geometry::Pose2& after);

}  // namespace conav::devices::dds
