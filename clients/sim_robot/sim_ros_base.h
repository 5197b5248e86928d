#pragma once

#include <atomic>
#include <string>

#include <CLI/CLI.hpp>

namespace conav::clients {

/// conav-sim-robot's command line.
struct SimRobotOptions {
  std::string odom_topic = "/odom", cmd_topic = "/cmd_vel";
  std::string cmd_vel_type = "twist";  ///< twist or twist-stamped.
  int cmd_vel_timeout_ms = 500;        ///< With twist-stamped: older commands are refused.
  int rate_hz = 50;
  std::string world_file, scenario, scan_topic = "/scan", laser_pose_text = "0,0,0", origin_text;
  int scan_hz = 10;
  bool publish_tf = false;  ///< /tf: map -> odom (a perfect localizer's), odom -> base_link.
  double odom_drift_m_per_m = 0.0, odom_drift_rad_per_m = 0.0;
  std::string map_topic = "/map";  ///< With a grid world: its grid, as map_server publishes it.
  double kidnap_after_m = 0.0;     ///< > 0: carried back kKidnapBackM once, after so many metres.
  /// With --world: a forward camera's JPEG frames (sensor_msgs/CompressedImage) here; "": none.
  std::string camera_topic;
  double camera_hz = 15.0;
  int camera_width = 320, camera_height = 240;
};

/// How far back along its own track a kidnapped robot is carried (m): past the 0.5 m a
/// relocalization is told from, onto ground it has just driven (so free of walls).
inline constexpr double kKidnapBackM = 0.7;

void add_sim_robot_flags(CLI::App& app, SimRobotOptions& o);

/// The simulated base on ROS 2 topics until `stop`: Twist (or TwistStamped, as Jazzy's
/// diff_drive_controller: a command stamped longer than cmd_vel_timeout_ms ago is refused) on
/// cmd_topic in (non-finite ones refused and counted), Odometry on odom_topic out at rate_hz, and
/// with a world file a LaserScan of it on scan_topic at scan_hz (and, for a grid world, its
/// grid on map_topic, reliable and transient local; with a camera_topic, JPEG frames of what a
/// forward camera sees of it at camera_hz, best effort, each with its capture time painted in,
/// sensing::paint_time_strip). Returns the exit code.
/// @throws std::runtime_error for a world file, a pose or a DDS entity that cannot be had.
int run_sim_robot(const SimRobotOptions& o, const std::atomic<bool>& stop);

}  // namespace conav::clients
