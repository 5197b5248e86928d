#include "devices/dds/tf_pose.h"

#include <cmath>

namespace conav::devices::dds {

std::optional<Odometry> localized(const std::optional<TimedTransform>& map_odom,
                                  const std::optional<TimedTransform>& odom_base,
                                  const std::optional<Odometry>& odometry, DeviceTime now,
                                  std::chrono::milliseconds map_timeout) {
  if (!map_odom || !odom_base || !odometry) return std::nullopt;
  Odometry out;
  out.pose = geometry::compose(map_odom->pose, odom_base->pose);
  out.speed_mps = odometry->speed_mps;
  out.yaw_rate_radps = odometry->yaw_rate_radps;
  const bool localization_lost = !map_odom->is_static && now - map_odom->received > map_timeout;
  out.stamp = localization_lost ? map_odom->received : odom_base->received;
  if (!odom_base->is_static && odometry->stamp < out.stamp) {
    out.stamp = odometry->stamp;  // The twist is as old as the odometry it came with.
  }
  return out;
}

std::pair<double, double> transform_jump(const geometry::Pose2& before,
                                         const geometry::Pose2& after) {
  return {std::hypot(after.x - before.x, after.y - before.y),
          std::abs(geometry::wrap_angle(after.theta - before.theta))};
}

}  // namespace conav::devices::dds
