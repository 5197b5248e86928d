// conav-sim-robot: a simulated base that behaves, on the wire, like a LIMO's ROS 2 driver:
// subscribes geometry_msgs/Twist on /cmd_vel, publishes nav_msgs/Odometry on /odom (its odom
// frame starts at 0, 0, 0). Twists with non-finite values are refused and counted.
#include <cmath>
#include <csignal>
#include <cstdio>
#include <thread>

#include <CLI/CLI.hpp>

#include "clients/common/command_line.h"

#include "devices/dds/ros2_conversions.h"
#include "devices/dds/ros2_entities.h"
#include "devices/sim/sim_robot_base.h"
#include "ros2_messages.h"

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
  if (const auto code = conav::clients::parse_command_line(app, argc, argv, "conav-sim-robot")) {
    return *code;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  namespace dds = conav::devices::dds;
  dds_entity_t p = 0, writer = 0, reader = 0;
  try {
    p = dds::checked(dds_create_participant(DDS_DOMAIN_DEFAULT, nullptr, nullptr), "participant");
    // As a ROS 2 driver: reliable both ways.
    writer = dds::make_ros_writer(
        p, dds::make_ros_topic(p, &nav_msgs_msg_dds__Odometry__desc, odom_topic));
    reader = dds::make_ros_reader(
        p, dds::make_ros_topic(p, &geometry_msgs_msg_dds__Twist__desc, cmd_topic), true);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav-sim-robot: error: %s\n", e.what());
    return 2;
  }
  using dds::dds_topic_name;
  std::printf("conav-sim-robot: %s -> %s\n", dds_topic_name(cmd_topic).c_str(),
              dds_topic_name(odom_topic).c_str());
  std::fflush(stdout);

  conav::devices::SimRobotBase base({0, 0, 0}, {1.0, 2.5});
  std::uint64_t accepted = 0, rejected = 0;
  const auto period = std::chrono::microseconds(1'000'000 / rate_hz);
  auto next = std::chrono::steady_clock::now();
  nav_msgs_msg_dds__Odometry_ out{};
  out.header.frame_id = const_cast<char*>("odom");
  out.child_frame_id = const_cast<char*>("base_link");
  while (!g_stop) {
    next += period;
    std::this_thread::sleep_until(next);
    void* samples[16] = {nullptr};
    dds_sample_info_t infos[16];
    const dds_return_t n = dds_take(reader, samples, infos, 16, 16);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto* t = static_cast<const geometry_msgs_msg_dds__Twist_*>(samples[i]);
      if (!std::isfinite(t->linear.x) || !std::isfinite(t->angular.z)) {
        ++rejected;
        continue;
      }
      ++accepted;
      base.command_twist(t->linear.x, t->angular.z);
    }
    if (n > 0) dds_return_loan(reader, samples, n);
    base.step(std::chrono::duration<double>(period).count(), std::chrono::steady_clock::now());
    const auto o = base.latest_odometry();
    out.pose.pose.position.x = o->pose.x;
    out.pose.pose.position.y = o->pose.y;
    out.pose.pose.orientation = conav::devices::dds::quaternion_of(o->pose.theta);
    out.twist.twist.linear.x = o->speed_mps;
    out.twist.twist.angular.z = o->yaw_rate_radps;
    out.header.stamp = conav::devices::dds::ros_now();
    dds_write(writer, &out);
  }
  std::printf("conav-sim-robot: twists accepted %llu, rejected %llu\n",
              static_cast<unsigned long long>(accepted), static_cast<unsigned long long>(rejected));
  dds_delete(p);
  return 0;
}
