#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "clients/common/command_line.h"
#include "clients/common/connection.h"

namespace conav::clients {

/// conav-robot's command line.
struct RobotOptions {
  ConnectionOptions connection;
  std::string session, token;
  std::string base_kind = "sim";  ///< sim (in-process) or dds (ROS 2 topics).
  std::string odom_topic = "/odom", cmd_vel_topic = "/cmd_vel", scan_topic = "/scan";
  std::string cmd_vel_type = "twist";  ///< twist or twist-stamped.
  std::string base_frame = "base_link";
  std::string pose_source = "odom";  ///< odom (through --odom-origin) or tf (localization).
  std::string map_frame = "map", odom_frame = "odom";
  int map_tf_timeout_ms = 1000;
  std::string origin_text;  ///< The odom frame's pose in the map; "": the start.
  std::string laser_pose_text = "0,0,0";
  double scan_to_server_hz = 10.0;  ///< Scans shown to the server a second; 0: none.
  std::string camera_topic;         ///< sensor_msgs/CompressedImage to send ("": none).
  double camera_max_fps = 15.0, camera_max_kbps = 4000.0;
  int deadman_ms = 200, odom_timeout_ms = 200, rate_hz = 50;
  std::string drive_log_path;
  std::string map_topic;  ///< nav_msgs/OccupancyGrid to upload ("": none).
};

/// Adds conav-robot's flags (the connection's included) to `app`, bound to `o`.
void add_robot_flags(CLI::App& app, RobotOptions& o);

}  // namespace conav::clients
