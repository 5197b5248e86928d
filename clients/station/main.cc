// conav-station: maps the stylus to u_ref (forward/back -> v, left/right -> omega) and streams
// pilot commands at its own rate, pipelined (replies are matched by seq, never waited for);
// renders the force itself on every device sample, F = k_f (u_cbf - u_ref(now)) from the
// latest set-point the server sent (guidance::force_at), so the spring's stiffness has no
// network delay and only its set-point is as old as the link; fades the force to zero when
// that set-point is older than --max-setpoint-age-ms.
#include <csignal>
#include <cstdio>
#include <thread>

#include <CLI/CLI.hpp>

#include "clients/common/client_logic.h"
#include "clients/common/command_line.h"
#include "clients/common/connection.h"
#include "clients/common/percentiles.h"
#include "clients/common/pilot_link.h"
#include "clients/common/session_stream_loop.h"
#include "clients/station/station_device.h"
#include "proto/convert/wire_limits.h"
#include "server/core/stylus/stylus_hand.h"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

using conav::clients::Clock;
using conav::clients::steady_seconds;

struct Options {
  std::string session, token;
  conav::clients::DeviceChoice device;
  int rate_hz = 100, device_hz = 1000, max_setpoint_age_ms = 500, ramp_ms = 200;
  std::size_t max_in_flight = 256;
  bool exit_at_goal = false;
  bool predict = true;
  conav::clients::StylusMapping mapping;
  /// The simulated pilot disagrees (steers sideways, ignoring the force) from this long after
  /// start, for disagree_for_s; 0: never.
  double disagree_at_s = 0.0, disagree_for_s = 2.0, disagree_lateral_m = 0.04;
};

/// What the station measured, for its summary at exit.
struct Stats {
  std::mutex mutex;
  // Bounded however long the station runs.
  conav::clients::SampleReservoir chain_us;         ///< Stylus sample -> force on the device.
  conav::clients::SampleReservoir round_trip_us;    ///< Command sent -> its reply received.
  conav::clients::SampleReservoir setpoint_age_us;  ///< Age of the set-point rendered.
  std::uint64_t sent = 0, replies = 0, held_back = 0, late = 0;
  std::optional<Clock::time_point> first_sent, last_reply;
};

/// The device's loop: on every stylus sample, the force of the latest set-point for the
/// command the stylus gives now, faded by the set-point's age; said once per episode when it
/// fades.
void render_loop(const Options& o, conav::devices::HapticDevice& device,
                 const conav::clients::PilotLink& link, Stats& stats) {
  const double max_age_s = 1e-3 * o.max_setpoint_age_ms;
  Clock::time_point last_stamp{};
  std::optional<conav::devices::StylusSample> last_sample;
  bool fading = false;
  while (!g_stop) {
    auto sample = device.wait_for_sample(last_stamp, std::chrono::milliseconds(50));
    const bool fresh = sample.has_value();
    if (!fresh) sample = last_sample;  // A silent device: keep fading what it holds.
    if (!sample) continue;
    last_sample = sample;
    last_stamp = sample->stamp;
    const conav::clients::PilotLink::Current c = link.current();
    const auto now = Clock::now();
    double scale = 0.0;
    double age_s = -1.0;
    if (c.born_s) {
      scale = conav::clients::force_scale(conav::clients::steady_time(*c.born_s), now,
                                          std::chrono::milliseconds(o.max_setpoint_age_ms),
                                          std::chrono::milliseconds(o.ramp_ms));
      age_s = steady_seconds(now) - *c.born_s;
      if ((age_s > max_age_s) != fading) {
        fading = !fading;
        std::printf(fading ? "conav-station: the guidance set-point is %.0f ms old (over %d ms): "
                             "fading the force to zero\n"
                           : "conav-station: the set-point is fresh again (%.0f ms old, limit "
                             "%d ms): force back\n",
                    1e3 * age_s, o.max_setpoint_age_ms);
        std::fflush(stdout);
      }
    }
    const auto command = o.mapping.to_command(sample->position_m);
    const auto f = conav::guidance::force_at(
        c.setpoint,
        conav::guidance::command_velocity(c.setpoint, command.speed_mps, command.yaw_rate_radps));
    device.command_force(scale * o.mapping.to_stylus_force(f.haptic.linear_n, f.haptic.angular_n));
    if (fresh) {
      const double us =
          std::chrono::duration<double, std::micro>(Clock::now() - sample->stamp).count();
      const std::lock_guard lock(stats.mutex);
      stats.chain_us.add(us);
      if (age_s >= 0.0) stats.setpoint_age_us.add(1e6 * age_s);
    }
  }
  device.command_force(Eigen::Vector3d::Zero());
}

/// The simulated device's servo loop, at --device-hz: each step is one stylus sample.
void sim_device_loop(conav::devices::SimHapticDevice& sim, const Options& o) {
  const auto period = std::chrono::microseconds(1'000'000 / o.device_hz);
  const auto start = Clock::now();
  auto next = start;
  int phase = 0;  // 0 before the disagreement, 1 during, 2 after.
  while (!g_stop) {
    next += period;
    std::this_thread::sleep_until(next);
    const double t = std::chrono::duration<double>(Clock::now() - start).count();
    if (o.disagree_at_s > 0.0 && phase == 0 && t >= o.disagree_at_s) {
      // At the hand's usual pace, to one side: a pilot who wants to go round the other way.
      sim.steer(Eigen::Vector3d(conav::stylus::StylusHand{}.engage_m, o.disagree_lateral_m, 0.0));
      phase = 1;
    } else if (phase == 1 && t >= o.disagree_at_s + o.disagree_for_s) {
      sim.yield_to_force();
      phase = 2;
    }
    sim.step(std::chrono::duration<double>(period).count(), Clock::now());
  }
}

/// One pilot stream: a reader thread matches replies; this thread sends at --rate-hz whatever
/// the replies do, skipping a tick while --max-in-flight commands are unanswered.
template <class Stream>
bool stream_commands(const Options& o, Stream& stream, grpc::ClientContext& ctx,
                     conav::devices::HapticDevice& device, conav::clients::PilotLink& link,
                     Stats& stats, std::uint64_t& seq) {
  link.new_stream();
  std::atomic<bool> broken{false}, streamed{false};
  std::thread reader([&] {
    conav::v1::GuidanceReply reply;
    while (stream.Read(&reply)) {
      const auto received = Clock::now();
      streamed = true;
      const auto round_trip = link.on_reply(reply, steady_seconds(received));
      {
        const std::lock_guard lock(stats.mutex);
        ++stats.replies;
        stats.last_reply = received;
        if (reply.late()) ++stats.late;
        if (round_trip) stats.round_trip_us.add(1e6 * *round_trip);
      }
      if (reply.at_goal() && o.exit_at_goal && !g_stop.exchange(true)) {
        std::printf("conav-station: at goal\n");
        std::fflush(stdout);
      }
    }
    broken = true;
  });
  // A Write held up by a backed-up link must not keep a stopping station waiting.
  std::thread canceller([&] {
    while (!g_stop && !broken) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ctx.TryCancel();
  });
  const auto period = std::chrono::microseconds(1'000'000 / o.rate_hz);
  auto next = Clock::now();
  while (!g_stop && !broken) {
    next += period;
    std::this_thread::sleep_until(next);
    // After a Write that blocked, send the newest command once, never a catch-up burst.
    if (Clock::now() - next > period) next = Clock::now();
    if (!link.may_send()) {
      const std::lock_guard lock(stats.mutex);
      ++stats.held_back;
      continue;
    }
    const auto sample = device.latest_sample();
    // No sample yet (a UDP device not heard from): a centred stylus, i.e. u_ref = 0.
    const auto c = o.mapping.to_command(sample ? sample->position_m : Eigen::Vector3d::Zero());
    conav::v1::PilotCommand cmd;
    cmd.set_seq(++seq);
    const auto sent = Clock::now();
    cmd.set_stamp_s(steady_seconds(sent));
    cmd.set_speed_mps(c.speed_mps);
    cmd.set_yaw_rate_radps(c.yaw_rate_radps);
    // Ask for the set-point of where the robot will be when the pilot's answer lands.
    if (o.predict) cmd.set_predict_s(std::min(link.round_trip_s(), conav::convert::kMaxPredictS));
    link.on_sent(cmd.seq(), cmd.stamp_s());
    if (!stream.Write(cmd)) break;
    const std::lock_guard lock(stats.mutex);
    ++stats.sent;
    if (!stats.first_sent) stats.first_sent = sent;
  }
  broken = true;
  canceller.join();
  reader.join();
  return streamed;
}

void print_summary(Stats& s) {
  const std::lock_guard lock(s.mutex);
  using conav::clients::latency_summary;
  std::printf("conav-station: stylus sample -> force rendered %s\n",
              latency_summary(s.chain_us).c_str());
  double span_s = 0.0;
  if (s.first_sent && s.last_reply) {
    span_s = std::chrono::duration<double>(*s.last_reply - *s.first_sent).count();
  }
  const double per_s = span_s > 0.0 ? 1.0 / span_s : 0.0;
  std::printf(
      "conav-station: commands sent %llu (%.1f/s), replies %llu (%.1f/s), held back at the "
      "in-flight limit %llu, late at the server %llu\n",
      static_cast<unsigned long long>(s.sent), per_s * static_cast<double>(s.sent),
      static_cast<unsigned long long>(s.replies), per_s * static_cast<double>(s.replies),
      static_cast<unsigned long long>(s.held_back), static_cast<unsigned long long>(s.late));
  std::printf("conav-station: round trip %s\n", latency_summary(s.round_trip_us).c_str());
  std::printf("conav-station: set-point age %s\n", latency_summary(s.setpoint_age_us).c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"conav-station: a haptic device's link to a conav-server session"};
  Options o;
  conav::clients::ConnectionOptions connection;
  conav::clients::add_connection_flags(app, connection);
  app.add_option("--session", o.session, "Session id")->required();
  app.add_option("--token", o.token, "Session token")->required();
  app.add_option("--device", o.device.kind, "Device: sim (in-process), udp, or dds (ROS 2 topics)")
      ->capture_default_str()
      ->check(CLI::IsMember({"sim", "udp", "dds"}));
  app.add_option("--pose-topic", o.device.pose_topic, "With --device dds: the stylus's PoseStamped")
      ->capture_default_str();
  app.add_option("--force-topic", o.device.force_topic,
                 "With --device dds: the WrenchStamped to render")
      ->capture_default_str();
  app.add_option("--udp-listen", o.device.udp_listen,
                 "With --device udp: where the device's datagrams come")
      ->capture_default_str();
  app.add_option("--rate-hz", o.rate_hz, "Pilot commands per second, sent whatever the replies do")
      ->capture_default_str()
      ->check(CLI::Range(1, 2000));
  app.add_option("--max-in-flight", o.max_in_flight,
                 "Most commands unanswered at once; past it a tick is skipped (latest wins)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  app.add_option("--device-hz", o.device_hz,
                 "The simulated device's sample rate (--device sim); force is rendered on each "
                 "sample of any device")
      ->capture_default_str()
      ->check(CLI::Range(10, 5000));
  app.add_option("--max-setpoint-age-ms", o.max_setpoint_age_ms,
                 "A set-point older than this (the age of the robot state behind it) starts the "
                 "force's ramp to zero")
      ->capture_default_str()
      ->check(CLI::Range(1, 600000));
  app.add_option("--ramp-ms", o.ramp_ms, "Length of that ramp")
      ->capture_default_str()
      ->check(CLI::Range(0, 600000));
  app.add_option("--deadband-m", o.mapping.deadband_m, "Stylus deadband")->capture_default_str();
  app.add_option("--max-device-force-n", o.mapping.max_device_force_n,
                 "The most force the device renders (its own limit)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  app.add_flag("--exit-at-goal", o.exit_at_goal, "Exit 0 once the session reports the goal");
  app.add_option("--sim-disagree-at-s", o.disagree_at_s,
                 "With --device sim: the simulated pilot steers sideways, ignoring the force, "
                 "this long after start (0: never)")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--sim-disagree-for-s", o.disagree_for_s, "For this long")
      ->check(CLI::Range(0.0, 3600.0))
      ->capture_default_str();
  app.add_option("--sim-disagree-lateral-m", o.disagree_lateral_m,
                 "How far sideways the stylus goes then (+: left)")
      ->check(CLI::Range(-0.08, 0.08))
      ->capture_default_str();
  app.add_flag("!--no-predict", o.predict,
               "Ask for set-points at the robot's pose now, not one round trip ahead");
  if (const auto code = conav::clients::parse_command_line(app, argc, argv, "conav-station")) {
    return *code;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::shared_ptr<grpc::Channel> channel;
  conav::clients::StationDevice d;
  try {
    channel = conav::clients::connect(connection);
    d = conav::clients::open_device(o.device);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav-station: error: %s\n", e.what());
    return 2;
  }
  conav::devices::HapticDevice& device = *d.device;
  conav::clients::PilotLink link(o.max_in_flight);
  Stats stats;
  std::thread sim_thread;
  if (d.sim != nullptr) sim_thread = std::thread([&] { sim_device_loop(*d.sim, o); });
  std::thread render([&] { render_loop(o, device, link, stats); });
  // The device link's refusals, every 10 s while there are any.
  std::thread reporter([&] {
    auto next = Clock::now() + std::chrono::seconds(10);
    while (!g_stop) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (Clock::now() < next) continue;
      next += std::chrono::seconds(10);
      if (d.refused() > 0) d.report_refused();
    }
  });

  std::uint64_t seq = 0;
  const auto open = [](conav::v1::CoNav::Stub& stub, grpc::ClientContext& ctx) {
    return stub.Pilot(&ctx);
  };
  const auto body = [&](auto& stream, grpc::ClientContext& ctx) {
    return stream_commands(o, stream, ctx, device, link, stats, seq);
  };
  conav::clients::run_session_stream(channel, {o.session, o.token}, g_stop, "conav-station", open,
                                     body);
  g_stop = true;
  render.join();
  reporter.join();
  if (sim_thread.joinable()) sim_thread.join();
  print_summary(stats);
  d.report_refused();
  return 0;
}
