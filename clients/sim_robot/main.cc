// conav-sim-robot: a simulated base that behaves, on the wire, like a LIMO's ROS 2 driver:
// subscribes geometry_msgs/Twist on /cmd_vel, publishes nav_msgs/Odometry on /odom (its odom
// frame starts at 0, 0, 0). Twists with non-finite values are refused and counted. With
// --world FILE it also publishes sensor_msgs/LaserScan on /scan (best effort, as lidar drivers
// do) of that world: its static obstacles, its moving ones and its walls, as a LIMO's 2-D
// lidar sees them (server/core/sensing/scan_simulator.h). The base does not collide: the
// tests judge clearance from the session's snapshots.
#include <cmath>
#include <csignal>
#include <cstdio>
#include <optional>
#include <random>
#include <thread>

#include <CLI/CLI.hpp>

#include "clients/common/command_line.h"

#include "devices/dds/ros2_conversions.h"
#include "devices/dds/ros2_entities.h"
#include "devices/sim/sim_robot_base.h"
#include "ros2_messages.h"
#include "server/config/map_yaml.h"
#include "server/config/pose_text.h"
#include "server/core/sensing/scan_simulator.h"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"conav-sim-robot: a simulated ROS 2 base on Cyclone DDS"};
  std::string odom_topic = "/odom", cmd_topic = "/cmd_vel";
  int rate_hz = 50;
  app.add_option("--odom-topic", odom_topic, "Odometry topic")->capture_default_str();
  app.add_option("--cmd-vel-topic", cmd_topic, "Twist topic")->capture_default_str();
  app.add_option("--rate-hz", rate_hz, "Odometry rate")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  std::string world_file, scan_topic = "/scan", laser_pose_text = "0,0,0", origin_text;
  int scan_hz = 10;
  app.add_option("--world", world_file,
                 "A map file (the --map format, plus moving_obstacles) whose obstacles the laser "
                 "sees; without it there is no laser");
  app.add_option("--scan-topic", scan_topic, "With --world: sensor_msgs/LaserScan topic")
      ->capture_default_str();
  app.add_option("--scan-hz", scan_hz, "With --world: scans per second")
      ->capture_default_str()
      ->check(CLI::Range(1, 50));
  app.add_option("--laser-pose", laser_pose_text, "The laser's pose x,y,theta on the base")
      ->capture_default_str();
  app.add_option("--odom-origin", origin_text,
                 "Pose x,y,theta of the odom frame in the world; default: the world's start");
  if (const auto code = conav::clients::parse_command_line(app, argc, argv, "conav-sim-robot")) {
    return *code;
  }
  std::optional<conav::config::MapDocument> world;
  conav::geometry::Pose2 laser_pose, origin;
  try {
    laser_pose = conav::config::parse_pose_text(laser_pose_text);
    if (!world_file.empty()) {
      world = conav::config::load_world_file(world_file);
      if (world->start) origin = *world->start;
    }
    if (!origin_text.empty()) origin = conav::config::parse_pose_text(origin_text);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav-sim-robot: error: %s\n", e.what());
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  namespace dds = conav::devices::dds;
  dds_entity_t p = 0, writer = 0, reader = 0, scan_writer = 0;
  try {
    p = dds::checked(dds_create_participant(DDS_DOMAIN_DEFAULT, nullptr, nullptr), "participant");
    // As a ROS 2 driver: reliable both ways.
    writer = dds::make_ros_writer(
        p, dds::make_ros_topic(p, &nav_msgs_msg_dds__Odometry__desc, odom_topic));
    reader = dds::make_ros_reader(
        p, dds::make_ros_topic(p, &geometry_msgs_msg_dds__Twist__desc, cmd_topic), true);
    if (world) {
      // A lidar driver's sensor-data QoS: best effort, keep the latest.
      dds_qos_t* q = dds_create_qos();
      dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
      scan_writer = dds::checked(
          dds_create_writer(
              p, dds::make_ros_topic(p, &sensor_msgs_msg_dds__LaserScan__desc, scan_topic), q,
              nullptr),
          "writer");
      dds_delete_qos(q);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav-sim-robot: error: %s\n", e.what());
    return 2;
  }
  using dds::dds_topic_name;
  std::printf("conav-sim-robot: %s -> %s\n", dds_topic_name(cmd_topic).c_str(),
              dds_topic_name(odom_topic).c_str());
  if (world) {
    std::printf("conav-sim-robot: world %s: %zu obstacles, %zu moving; laser on %s at %d Hz\n",
                world_file.c_str(), world->map.obstacles.size(), world->moving_obstacles.size(),
                dds_topic_name(scan_topic).c_str(), scan_hz);
  }
  std::fflush(stdout);

  conav::devices::SimRobotBase base({0, 0, 0}, {1.0, 2.5});
  // The world's clock starts with the base's first motion, so a moving obstacle meets the
  // robot at the same point of its drive in every run, however long the set-up took.
  std::optional<std::chrono::steady_clock::time_point> world_start;
  std::mt19937_64 rng(1);
  std::vector<conav::geometry::Circle> seen;
  const int ticks_per_scan = std::max(1, rate_hz / scan_hz);
  std::uint64_t tick = 0;
  std::uint64_t accepted = 0, rejected = 0;
  const auto period = std::chrono::microseconds(1'000'000 / rate_hz);
  auto next = std::chrono::steady_clock::now();
  nav_msgs_msg_dds__Odometry_ out{};
  out.header.frame_id = const_cast<char*>("odom");
  out.child_frame_id = const_cast<char*>("base_link");
  while (!g_stop) {
    next += period;
    std::this_thread::sleep_until(next);
    conav::devices::dds::take_each<geometry_msgs_msg_dds__Twist_>(reader, [&](const auto& t) {
      if (!std::isfinite(t.linear.x) || !std::isfinite(t.angular.z)) {
        ++rejected;
        return;
      }
      ++accepted;
      base.command_twist(t.linear.x, t.angular.z);
      if (world && !world_start && (t.linear.x != 0.0 || t.angular.z != 0.0)) {
        world_start = std::chrono::steady_clock::now();
        // The steady clock (CLOCK_MONOTONIC), for whoever wants to know where things were.
        std::printf("conav-sim-robot: world clock started at t=%.6f\n",
                    std::chrono::duration<double>(world_start->time_since_epoch()).count());
        std::fflush(stdout);
      }
    });
    base.step(std::chrono::duration<double>(period).count(), std::chrono::steady_clock::now());
    const auto o = base.latest_odometry();
    out.pose.pose.position.x = o->pose.x;
    out.pose.pose.position.y = o->pose.y;
    out.pose.pose.orientation = conav::devices::dds::quaternion_of(o->pose.theta);
    out.twist.twist.linear.x = o->speed_mps;
    out.twist.twist.angular.z = o->yaw_rate_radps;
    out.header.stamp = conav::devices::dds::ros_now();
    dds_write(writer, &out);
    if (world && ++tick % static_cast<std::uint64_t>(ticks_per_scan) == 0) {
      const double t_s =
          world_start
              ? std::chrono::duration<double>(std::chrono::steady_clock::now() - *world_start)
                    .count()
              : 0.0;
      seen = world->map.obstacles;
      for (const auto& m : world->moving_obstacles) seen.push_back(m.at(t_s));
      const auto laser =
          conav::geometry::compose(conav::geometry::compose(origin, o->pose), laser_pose);
      const conav::sensing::LaserScan scan =
          conav::sensing::simulate_scan(seen, world->map.bounds, laser, {}, rng);
      const sensor_msgs_msg_dds__LaserScan_ msg = conav::devices::dds::to_ros(scan, 1.0 / scan_hz);
      dds_write(scan_writer, &msg);
    }
  }
  std::printf("conav-sim-robot: twists accepted %llu, rejected %llu\n",
              static_cast<unsigned long long>(accepted), static_cast<unsigned long long>(rejected));
  dds_delete(p);
  return 0;
}
