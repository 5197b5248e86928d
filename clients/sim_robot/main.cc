// conav-sim-robot: a simulated base that behaves, on the wire, like a LIMO's ROS 2 driver:
// subscribes geometry_msgs/Twist (or, --cmd-vel-type twist-stamped, TwistStamped judged by its
// stamp as Jazzy's diff_drive_controller does) on /cmd_vel, publishes nav_msgs/Odometry on /odom
// (its odom frame starts at 0, 0, 0). Twists with non-finite values are refused and counted. With
// --world FILE it also publishes sensor_msgs/LaserScan on /scan (best effort, as lidar drivers
// do) of that world: its static obstacles, its moving ones and its walls, and for a map_server
// (grid) world its occupied cells, as a LIMO's 2-D lidar sees them
// (server/core/sensing/scan_simulator.h); a grid world's grid also goes out on /map. With
// --publish-tf it publishes /tf as odometry and a localizer would, and --kidnap-after-m makes
// that localizer relocalize once. The base does not collide: the tests judge clearance from the
// session's snapshots.
#include <csignal>
#include <cstdio>

#include <CLI/CLI.hpp>

#include "clients/common/command_line.h"
#include "clients/sim_robot/sim_ros_base.h"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"conav-sim-robot: a simulated ROS 2 base on Cyclone DDS"};
  conav::clients::SimRobotOptions o;
  conav::clients::add_sim_robot_flags(app, o);
  if (const auto code = conav::clients::parse_command_line(app, argc, argv, "conav-sim-robot")) {
    return *code;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    return conav::clients::run_sim_robot(o, g_stop);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav-sim-robot: error: %s\n", e.what());
    return 2;
  }
}
