// conav-station: maps the stylus to u_ref (forward/back -> v, left/right -> omega), streams
// pilot commands, and renders the returned force on the stylus in a local loop at the
// device's rate, ramping it to zero when replies go stale.
#include <csignal>
#include <cstdio>
#include <thread>

#include <CLI/CLI.hpp>

#include "clients/common/command_line.h"

#include "clients/common/client_logic.h"
#include "clients/common/connection.h"
#include "clients/common/percentiles.h"
#include "clients/common/session_stream_loop.h"
#include "devices/dds/dds_haptic_device.h"
#include "devices/sim/sim_haptic_device.h"
#include "devices/udp/udp_haptic_link.h"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

using conav::clients::Clock;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"conav-station: a haptic device's link to a conav-server session"};
  std::string session, token, device_kind = "sim";
  conav::clients::ConnectionOptions connection;
  int rate_hz = 100, device_hz = 500, stale_ms = 100, ramp_ms = 200;
  bool exit_at_goal = false;
  conav::clients::StylusMapping mapping;
  conav::clients::add_connection_flags(app, connection);
  app.add_option("--session", session, "Session id")->required();
  app.add_option("--token", token, "Session token")->required();
  std::string udp_listen = "127.0.0.1:47000";
  std::string pose_topic = "/phantom/pose", force_topic = "/phantom/force_feedback";
  app.add_option("--device", device_kind, "Device: sim (in-process), udp, or dds (ROS 2 topics)")
      ->capture_default_str()
      ->check(CLI::IsMember({"sim", "udp", "dds"}));
  app.add_option("--pose-topic", pose_topic, "With --device dds: the stylus's PoseStamped")
      ->capture_default_str();
  app.add_option("--force-topic", force_topic, "With --device dds: the WrenchStamped to render")
      ->capture_default_str();
  app.add_option("--udp-listen", udp_listen, "With --device udp: where the device's datagrams come")
      ->capture_default_str();
  app.add_option("--rate-hz", rate_hz, "Pilot commands per second")
      ->capture_default_str()
      ->check(CLI::Range(1, 2000));
  app.add_option("--device-hz", device_hz, "Force-rendering rate")
      ->capture_default_str()
      ->check(CLI::Range(10, 5000));
  app.add_option("--stale-ms", stale_ms, "Replies older than this start the force's ramp to zero")
      ->capture_default_str();
  app.add_option("--ramp-ms", ramp_ms, "Length of that ramp")->capture_default_str();
  app.add_option("--deadband-m", mapping.deadband_m, "Stylus deadband")->capture_default_str();
  app.add_option("--max-device-force-n", mapping.max_device_force_n,
                 "The most force the device renders (its own limit)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  app.add_flag("--exit-at-goal", exit_at_goal, "Exit 0 once the session reports the goal");
  if (const auto code = conav::clients::parse_command_line(app, argc, argv, "conav-station")) {
    return *code;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::shared_ptr<grpc::Channel> channel;
  try {
    channel = conav::clients::connect(connection);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav-station: error: %s\n", e.what());
    return 2;
  }

  // Which device runs is chosen here only; everything below sees a HapticDevice.
  std::unique_ptr<conav::devices::HapticDevice> device_owner;
  conav::devices::SimHapticDevice* sim = nullptr;
  conav::devices::udp::UdpHapticDevice* udp = nullptr;
  conav::devices::dds::DdsHapticDevice* dds = nullptr;
  try {
    if (device_kind == "dds") {
      auto d = std::make_unique<conav::devices::dds::DdsHapticDevice>(pose_topic, force_topic);
      dds = d.get();
      device_owner = std::move(d);
    } else if (device_kind == "udp") {
      auto u = std::make_unique<conav::devices::udp::UdpHapticDevice>(udp_listen, "");
      udp = u.get();
      std::printf("conav-station: udp listening on %u\n", u->local_port());
      std::fflush(stdout);
      device_owner = std::move(u);
    } else {
      auto s = std::make_unique<conav::devices::SimHapticDevice>(
          conav::devices::SimHapticDevice::Params{});
      sim = s.get();
      device_owner = std::move(s);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav-station: error: %s\n", e.what());
    return 2;
  }
  conav::devices::HapticDevice& device = *device_owner;
  // The device link's refusals: at exit, and every 10 s while there are any.
  const auto refused = [&]() -> std::uint64_t {
    if (udp != nullptr) {
      const auto n = udp->counts();
      return n.malformed + n.reordered + n.stale;
    }
    return dds != nullptr ? dds->rejected() : 0;
  };
  const auto report_refused = [&] {
    if (udp != nullptr) {
      const auto n = udp->counts();
      std::printf(
          "conav-station: stylus datagrams accepted %llu, malformed %llu, reordered %llu, "
          "stale %llu\n",
          static_cast<unsigned long long>(n.accepted), static_cast<unsigned long long>(n.malformed),
          static_cast<unsigned long long>(n.reordered), static_cast<unsigned long long>(n.stale));
    } else if (dds != nullptr) {
      std::printf("conav-station: stylus samples refused (non-finite) %llu\n",
                  static_cast<unsigned long long>(dds->rejected()));
    }
    std::fflush(stdout);
  };
  std::mutex reply_mutex;
  std::optional<Clock::time_point> last_reply;
  double force_v = 0.0, force_w = 0.0;
  // The chain stylus sample -> command -> reply -> rendered force, measured here: the sample's
  // arrival time rides with its reply until the render loop first renders that reply.
  std::optional<Clock::time_point> unrendered_sample;
  std::vector<double> chain_us;

  // The device's loop: render the latest force, scaled down as replies go stale.
  std::thread render([&] {
    const auto period = std::chrono::microseconds(1'000'000 / device_hz);
    auto next = Clock::now();
    auto next_report = Clock::now() + std::chrono::seconds(10);
    while (!g_stop) {
      next += period;
      std::this_thread::sleep_until(next);
      double scale, v, w;
      {
        const std::lock_guard lock(reply_mutex);
        scale = conav::clients::force_scale(last_reply, Clock::now(),
                                            std::chrono::milliseconds(stale_ms),
                                            std::chrono::milliseconds(ramp_ms));
        v = force_v;
        w = force_w;
        if (unrendered_sample) {
          chain_us.push_back(
              std::chrono::duration<double, std::micro>(Clock::now() - *unrendered_sample).count());
          unrendered_sample.reset();
        }
      }
      device.command_force(scale * mapping.to_stylus_force(v, w));
      if (Clock::now() >= next_report) {
        if (refused() > 0) report_refused();
        next_report += std::chrono::seconds(10);
      }
      if (sim != nullptr) sim->step(std::chrono::duration<double>(period).count(), Clock::now());
    }
    device.command_force(Eigen::Vector3d::Zero());
  });

  std::uint64_t seq = 0;
  const auto open = [](conav::v1::CoNav::Stub& stub, grpc::ClientContext& ctx) {
    return stub.Pilot(&ctx);
  };
  const auto stream_commands = [&](auto& stream) {
    bool streamed = false;
    auto next = Clock::now();
    while (!g_stop) {
      next += std::chrono::microseconds(1'000'000 / rate_hz);
      std::this_thread::sleep_until(next);
      const auto sample = device.latest_sample();
      // No sample yet (a UDP device not heard from): a centred stylus, i.e. u_ref = 0.
      const auto c = mapping.to_command(sample ? sample->position_m : Eigen::Vector3d::Zero());
      conav::v1::PilotCommand cmd;
      cmd.set_seq(++seq);
      cmd.set_stamp_s(std::chrono::duration<double>(Clock::now().time_since_epoch()).count());
      cmd.set_speed_mps(c.speed_mps);
      cmd.set_yaw_rate_radps(c.yaw_rate_radps);
      conav::v1::GuidanceReply reply;
      if (!stream.Write(cmd) || !stream.Read(&reply)) break;
      streamed = true;
      {
        const std::lock_guard lock(reply_mutex);
        last_reply = Clock::now();
        force_v = reply.rejected() ? 0.0 : reply.force_linear_n();
        force_w = reply.rejected() ? 0.0 : reply.force_angular_n();
        if (sample) unrendered_sample = sample->stamp;
      }
      if (reply.at_goal() && exit_at_goal) {
        std::printf("conav-station: at goal\n");
        std::fflush(stdout);
        g_stop = true;
      }
    }
    return streamed;
  };
  conav::clients::run_session_stream(channel, {session, token}, g_stop, "conav-station", open,
                                     stream_commands);
  render.join();
  std::printf("conav-station: stylus sample -> force rendered %s\n",
              conav::clients::latency_summary(std::move(chain_us)).c_str());
  report_refused();
  return 0;
}
