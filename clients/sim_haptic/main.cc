// conav-sim-haptic: a simulated haptic device as a process of its own, speaking the UDP link:
// it sends stylus samples to a station at the device's rate and renders the forces it gets.
#include <csignal>
#include <cstdio>
#include <thread>

#include <CLI/CLI.hpp>

#include "clients/common/command_line.h"

#include "devices/dds/ros2_conversions.h"
#include "devices/dds/ros2_entities.h"
#include "devices/sim/sim_haptic_device.h"
#include "devices/udp/udp_haptic_link.h"
#include "ros2_messages.h"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }
/// The simulated stylus as a ROS 2 Geomagic driver would publish it.
int run_dds(int rate_hz) {
  namespace dds = conav::devices::dds;
  dds_entity_t p = 0, writer = 0, reader = 0;
  try {
    p = dds::checked(dds_create_participant(DDS_DOMAIN_DEFAULT, nullptr, nullptr), "participant");
    writer = dds::make_ros_writer(
        p, dds::make_ros_topic(p, &geometry_msgs_msg_dds__PoseStamped__desc, "/phantom/pose"));
    reader =
        dds::make_ros_reader(p,
                             dds::make_ros_topic(p, &geometry_msgs_msg_dds__WrenchStamped__desc,
                                                 "/phantom/force_feedback"),
                             true);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav-sim-haptic: error: %s\n", e.what());
    return 2;
  }
  std::printf("conav-sim-haptic: dds rt/phantom/force_feedback -> rt/phantom/pose\n");
  std::fflush(stdout);
  conav::devices::SimHapticDevice stylus({});
  std::uint64_t rejected = 0;
  std::optional<std::chrono::steady_clock::time_point> last_force;
  Eigen::Vector3d force_n = Eigen::Vector3d::Zero();
  const auto period = std::chrono::microseconds(1'000'000 / rate_hz);
  auto next = std::chrono::steady_clock::now();
  geometry_msgs_msg_dds__PoseStamped_ out{};
  out.header.frame_id = const_cast<char*>("stylus");
  while (!g_stop) {
    next += period;
    std::this_thread::sleep_until(next);
    void* samples[16] = {nullptr};
    dds_sample_info_t infos[16];
    const dds_return_t n = dds_take(reader, samples, infos, 16, 16);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto* w = static_cast<const geometry_msgs_msg_dds__WrenchStamped_*>(samples[i]);
      const Eigen::Vector3d f(w->wrench.force.x, w->wrench.force.y, w->wrench.force.z);
      if (!f.allFinite()) {
        ++rejected;
        continue;
      }
      force_n = f;
      last_force = std::chrono::steady_clock::now();
    }
    if (n > 0) dds_return_loan(reader, samples, n);
    const bool fresh = last_force && std::chrono::steady_clock::now() - *last_force <
                                         std::chrono::milliseconds(200);
    stylus.command_force(fresh ? force_n : Eigen::Vector3d::Zero());
    stylus.step(std::chrono::duration<double>(period).count(), std::chrono::steady_clock::now());
    const auto s = stylus.latest_sample();
    out.pose.position.x = s->position_m.x();
    out.pose.position.y = s->position_m.y();
    out.pose.position.z = s->position_m.z();
    out.pose.orientation.w = 1.0;
    out.header.stamp = conav::devices::dds::ros_now();
    dds_write(writer, &out);
  }
  std::printf("conav-sim-haptic: forces rejected %llu\n",
              static_cast<unsigned long long>(rejected));
  dds_delete(p);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"conav-sim-haptic: a simulated stylus on the UDP haptic link"};
  std::string station = "127.0.0.1:47000", local = "127.0.0.1:0";
  int rate_hz = 1000;
  std::string transport = "udp";
  app.add_option("--transport", transport,
                 "udp, or dds (PoseStamped on /phantom/pose, "
                 "WrenchStamped from /phantom/force_feedback)")
      ->capture_default_str()
      ->check(CLI::IsMember({"udp", "dds"}));
  app.add_option("--station", station, "conav-station's UDP address")->capture_default_str();
  app.add_option("--listen", local, "This device's UDP address")->capture_default_str();
  app.add_option("--rate-hz", rate_hz, "Samples per second")
      ->capture_default_str()
      ->check(CLI::Range(10, 5000));
  if (const auto code = conav::clients::parse_command_line(app, argc, argv, "conav-sim-haptic")) {
    return *code;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (transport == "dds") return run_dds(rate_hz);
  try {
    conav::devices::SimHapticDevice stylus({});
    conav::devices::udp::Endpoint link(local, station, conav::devices::udp::Kind::kForce,
                                       50'000'000);
    std::printf("conav-sim-haptic: udp %u -> %s\n", link.local_port(), station.c_str());
    std::fflush(stdout);
    const auto period = std::chrono::microseconds(1'000'000 / rate_hz);
    auto next = std::chrono::steady_clock::now();
    while (!g_stop) {
      next += period;
      std::this_thread::sleep_until(next);
      // The force holds until a newer one arrives; a silent station means none.
      const auto f = link.latest();
      const bool fresh =
          f && std::chrono::steady_clock::now() - f->second < std::chrono::milliseconds(200);
      stylus.command_force(fresh ? f->first.payload : Eigen::Vector3d::Zero());
      stylus.step(std::chrono::duration<double>(period).count(), std::chrono::steady_clock::now());
      const auto s = stylus.latest_sample();
      link.send(conav::devices::udp::Kind::kStylus, s->position_m, s->button);
    }
    const auto c = link.counts();
    std::printf(
        "conav-sim-haptic: forces accepted %llu, malformed %llu, reordered %llu, stale %llu\n",
        static_cast<unsigned long long>(c.accepted), static_cast<unsigned long long>(c.malformed),
        static_cast<unsigned long long>(c.reordered), static_cast<unsigned long long>(c.stale));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav-sim-haptic: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
