#pragma once

#include <optional>
#include <string>

#include "devices/api/robot_base.h"
#include "ros2_messages.h"
#include "server/core/geometry/occupancy_grid.h"
#include "server/core/sensing/scan_circles.h"

namespace conav::devices::dds {

/// Planar yaw of a unit quaternion (rad).
double yaw_of(const geometry_msgs_msg_dds__Quaternion_& q);
/// The quaternion of a planar yaw.
geometry_msgs_msg_dds__Quaternion_ quaternion_of(double yaw_rad);

/// An Odometry message as conav odometry, or nothing when a used field is not finite or the
/// quaternion is degenerate (the sample must be refused, never acted on).
std::optional<Odometry> from_ros(const nav_msgs_msg_dds__Odometry_& m, DeviceTime received);

/// The most beams a scan may have: a 2-D lidar has hundreds to a few thousand.
inline constexpr std::size_t kMaxScanBeams = 20'000;

/// A LaserScan message as a scan, or nothing when its geometry is unusable: a non-finite
/// angle_min, angle_increment or range limit, a zero increment, range limits that are not
/// 0 <= range_min < range_max, no beams or more than kMaxScanBeams. Single ranges that are
/// not finite are kept: they are "no return", which scan_circles skips.
std::optional<sensing::LaserScan> from_ros(const sensor_msgs_msg_dds__LaserScan_& m);

/// A scan as a LaserScan message (frame "laser", no intensities, stamped now). The message
/// borrows the scan's ranges: write it while `scan` lives and is unchanged.
sensor_msgs_msg_dds__LaserScan_ to_ros(const sensing::LaserScan& scan, double scan_period_s);

/// Now as a ROS 2 header stamp: the system clock (wall time since the Unix epoch), which is
/// what a ROS 2 node's clock gives when it is not on simulated time.
builtin_interfaces_msg_dds__Time_ ros_now();

/// A Twist with the planar command (v along x, omega about z).
geometry_msgs_msg_dds__Twist_ twist_of(double speed_mps, double yaw_rate_radps);

/// The same as a TwistStamped, stamped now (ros_now()) in `frame_id` (the base's frame, as
/// Jazzy's diff_drive_controller wants it). The message borrows `frame_id`: write it while the
/// string lives.
geometry_msgs_msg_dds__TwistStamped_ twist_stamped_of(double speed_mps, double yaw_rate_radps,
                                                      const std::string& frame_id);

/// A nav_msgs/OccupancyGrid (map_server's, slam_toolbox's /map) as a grid: its cells as they
/// are, -1 as unknown (255: the same byte), the origin's yaw from its quaternion; the
/// resolution is float32 on the wire and rounded to 6 significant digits (0.05 stays 0.05).
/// @throws std::invalid_argument "/map: ..." naming the field: data that is not width x
///   height cells, a cell outside -1..100, a degenerate quaternion, or what validate_grid
///   refuses (the size limit, a non-finite resolution or origin).
geometry::OccupancyGrid grid_of(const nav_msgs_msg_dds__OccupancyGrid_& m);

/// The grid as an OccupancyGrid stamped now in `frame_id`. The message borrows the grid's
/// cells and `frame_id`: write it while both live and are unchanged.
nav_msgs_msg_dds__OccupancyGrid_ to_ros(const geometry::OccupancyGrid& grid,
                                        const std::string& frame_id);

/// A header stamp's age against now on the system clock (s; negative for one from the future).
double stamp_age_s(const builtin_interfaces_msg_dds__Time_& stamp);

}  // namespace conav::devices::dds
