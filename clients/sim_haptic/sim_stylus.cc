#include "clients/sim_haptic/sim_stylus.h"

#include <cstdio>
#include <optional>
#include <thread>

#include "devices/dds/ros2_conversions.h"
#include "devices/dds/ros2_entities.h"
#include "devices/sim/sim_haptic_device.h"
#include "devices/udp/udp_haptic_link.h"
#include "ros2_messages.h"

namespace conav::clients {

/// The simulated stylus as a ROS 2 Geomagic driver would publish it.
int run_dds_stylus(int rate_hz, const std::atomic<bool>& stop) {
  namespace dds = devices::dds;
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
  while (!stop) {
    next += period;
    std::this_thread::sleep_until(next);
    conav::devices::dds::take_each<geometry_msgs_msg_dds__WrenchStamped_>(
        reader, [&](const auto& w) {
          const Eigen::Vector3d f(w.wrench.force.x, w.wrench.force.y, w.wrench.force.z);
          if (!f.allFinite()) {
            ++rejected;
            return;
          }
          force_n = f;
          last_force = std::chrono::steady_clock::now();
        });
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

int run_udp_stylus(int rate_hz, const std::string& local, const std::string& station,
                   const std::atomic<bool>& stop) {
  try {
    conav::devices::SimHapticDevice stylus({});
    conav::devices::udp::Endpoint link(local, station, conav::devices::udp::Kind::kForce,
                                       50'000'000);
    std::printf("conav-sim-haptic: udp %u -> %s\n", link.local_port(), station.c_str());
    std::fflush(stdout);
    const auto period = std::chrono::microseconds(1'000'000 / rate_hz);
    auto next = std::chrono::steady_clock::now();
    while (!stop) {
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

}  // namespace conav::clients
