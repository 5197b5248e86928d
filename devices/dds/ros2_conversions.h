#pragma once

#include <optional>

#include "devices/api/robot_base.h"
#include "ros2_messages.h"

namespace conav::devices::dds {

/// Planar yaw of a unit quaternion (rad).
double yaw_of(const geometry_msgs_msg_dds__Quaternion_& q);
/// The quaternion of a planar yaw.
geometry_msgs_msg_dds__Quaternion_ quaternion_of(double yaw_rad);

/// An Odometry message as conav odometry, or nothing when a used field is not finite or the
/// quaternion is degenerate (the sample must be refused, never acted on).
std::optional<Odometry> from_ros(const nav_msgs_msg_dds__Odometry_& m, DeviceTime received);

/// Now as a ROS 2 header stamp: the system clock (wall time since the Unix epoch), which is
/// what a ROS 2 node's clock gives when it is not on simulated time.
builtin_interfaces_msg_dds__Time_ ros_now();

/// A Twist with the planar command (v along x, omega about z).
geometry_msgs_msg_dds__Twist_ twist_of(double speed_mps, double yaw_rate_radps);

}  // namespace conav::devices::dds
