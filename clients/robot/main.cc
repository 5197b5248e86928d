// conav-robot: streams a base's odometry into a session's Robot stream and drives the base
// with the commands it gets back. Its own deadman stops the base when no fresh command has
// come within the timeout, or the server is gone; it reconnects with backoff and resumes.
// With a ROS 2 base (--base dds) it also reads the laser (sensor_msgs/LaserScan on /scan) and
// sends what it sees to the session as sensed obstacles, from a thread of its own.
#include <csignal>
#include <cstdio>
#include <memory>
#include <thread>

#include <CLI/CLI.hpp>

#include "clients/common/command_line.h"

#include "clients/common/client_logic.h"
#include "clients/common/connection.h"
#include "clients/common/percentiles.h"
#include "clients/common/session_stream_loop.h"
#include "clients/robot/laser_link.h"
#include "devices/dds/dds_laser_scanner.h"
#include "devices/dds/dds_robot_base.h"
#include "devices/dds/ros2_entities.h"
#include "devices/sim/sim_robot_base.h"
#include "proto/convert/geometry_wire.h"
#include "server/config/pose_text.h"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

using conav::clients::Clock;

/// Prints a line whenever the commanded twist changes between moving and stopped, or why.
class TwistLog {
 public:
  void note(double v, double w, const char* why) {
    const bool moving = v != 0.0 || w != 0.0;
    const std::lock_guard lock(mutex_);
    if (moving == moving_ && why == why_) return;
    moving_ = moving;
    why_ = why;
    const double t = std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
    std::printf("conav-robot: t=%.3f twist %.3f %.3f (%s)\n", t, v, w, why);
    std::fflush(stdout);
  }

 private:
  std::mutex mutex_;
  bool moving_ = true;
  const char* why_ = "";
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"conav-robot: a robot base's link to a conav-server session"};
  std::string session, token, base_kind = "sim", origin_text;
  conav::clients::ConnectionOptions connection;
  int deadman_ms = 200, rate_hz = 50, odom_timeout_ms = 200;
  conav::clients::add_connection_flags(app, connection);
  app.add_option("--session", session, "Session id")->required();
  app.add_option("--token", token, "Session token")->required();
  std::string odom_topic = "/odom", cmd_vel_topic = "/cmd_vel";
  app.add_option("--base", base_kind, "Base: sim (in-process) or dds (ROS 2 topics)")
      ->capture_default_str()
      ->check(CLI::IsMember({"sim", "dds"}));
  app.add_option("--odom-topic", odom_topic, "With --base dds: nav_msgs/Odometry topic")
      ->capture_default_str();
  app.add_option("--cmd-vel-topic", cmd_vel_topic, "With --base dds: geometry_msgs/Twist topic")
      ->capture_default_str();
  app.add_option(
      "--odom-origin", origin_text,
      "Pose x,y,theta of the base's odom frame in the map; default: the session's start");
  app.add_option("--deadman-ms", deadman_ms, "Zero twist when no fresh command for this long")
      ->capture_default_str()
      ->check(CLI::Range(10, 10000));
  app.add_option("--odom-timeout-ms", odom_timeout_ms,
                 "Odometry older than this is not forwarded, and the base is stopped")
      ->capture_default_str()
      ->check(CLI::Range(10, 10000));
  app.add_option("--rate-hz", rate_hz, "Odometry rate")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  std::string scan_topic = "/scan", laser_pose_text = "0,0,0";
  app.add_option("--scan-topic", scan_topic,
                 "With --base dds: sensor_msgs/LaserScan topic whose obstacles go to the session "
                 "as sensed ones; empty: no laser")
      ->capture_default_str();
  app.add_option("--laser-pose", laser_pose_text,
                 "The laser's mounting pose x,y,theta on the base (m, m, rad)")
      ->capture_default_str();
  std::string drive_log_path;
  app.add_option("--drive-log", drive_log_path,
                 "Write every drive command received here, a JSON object a line (t_s on the "
                 "steady clock, the twist, pilot_stale, and the pilot command's seq and stamp)");
  if (const auto code = conav::clients::parse_command_line(app, argc, argv, "conav-robot")) {
    return *code;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> drive_log(nullptr, &std::fclose);
  if (!drive_log_path.empty()) {
    drive_log.reset(std::fopen(drive_log_path.c_str(), "w"));
    if (!drive_log) {
      std::fprintf(stderr, "conav-robot: error: cannot write --drive-log %s\n",
                   drive_log_path.c_str());
      return 2;
    }
  }

  std::shared_ptr<grpc::Channel> channel;
  conav::geometry::Pose2 origin, laser_pose;
  try {
    laser_pose = conav::config::parse_pose_text(laser_pose_text);
    channel = conav::clients::connect(connection);
    auto stub = conav::v1::CoNav::NewStub(channel);
    grpc::ClientContext ctx;
    conav::clients::authorize(ctx, session, token);
    conav::v1::GetSessionRequest req;
    req.set_session_id(session);
    conav::v1::SessionInfo info;
    const grpc::Status s = stub->GetSession(&ctx, req, &info);
    if (!s.ok()) throw std::runtime_error(conav::clients::describe(s));
    origin = origin_text.empty() ? conav::convert::from_proto(info.start())
                                 : conav::config::parse_pose_text(origin_text);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav-robot: error: %s\n", e.what());
    return 2;
  }

  // Which base runs is chosen here only. The simulated base's odometry starts at its odom
  // frame's origin, as a LIMO's does.
  std::unique_ptr<conav::devices::RobotBase> base_owner;
  conav::devices::SimRobotBase* sim = nullptr;
  conav::devices::dds::DdsRobotBase* dds = nullptr;
  std::unique_ptr<conav::devices::dds::DdsLaserScanner> laser;
  try {
    if (base_kind == "dds") {
      auto d = std::make_unique<conav::devices::dds::DdsRobotBase>(odom_topic, cmd_vel_topic);
      dds = d.get();
      base_owner = std::move(d);
      if (!scan_topic.empty()) {
        laser = std::make_unique<conav::devices::dds::DdsLaserScanner>(scan_topic);
        std::printf("conav-robot: laser on %s at %.3f,%.3f,%.3f on the base\n",
                    conav::devices::dds::dds_topic_name(scan_topic).c_str(), laser_pose.x,
                    laser_pose.y, laser_pose.theta);
      }
    } else {
      auto s = std::make_unique<conav::devices::SimRobotBase>(
          conav::geometry::Pose2{0, 0, 0}, conav::devices::SimRobotBase::Limits{1.0, 2.5});
      sim = s.get();
      base_owner = std::move(s);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav-robot: error: %s\n", e.what());
    return 2;
  }
  conav::devices::RobotBase& base = *base_owner;
  // A ROS base gets its twist at 50 Hz (cmd_vel's usual rate); the in-process one at 200 Hz.
  const auto base_period = std::chrono::milliseconds(sim != nullptr ? 5 : 20);
  conav::clients::Deadman deadman{std::chrono::milliseconds(deadman_ms)};
  std::mutex deadman_mutex;
  TwistLog log;
  // What the robot acts on must be fresh: odometry older than this (none at all, or only
  // refused samples, since) is neither forwarded nor driven on.
  const auto odom_timeout = std::chrono::milliseconds(odom_timeout_ms);
  const auto fresh_odometry = [&] {
    const auto odom = base.latest_odometry();
    return odom && Clock::now() - odom->stamp <= odom_timeout ? odom : std::nullopt;
  };
  const auto report_refused = [&] {
    if (dds != nullptr) {
      std::printf("conav-robot: odometry samples refused (non-finite or degenerate) %llu\n",
                  static_cast<unsigned long long>(dds->rejected()));
      std::fflush(stdout);
    }
  };

  // The base's own loop: apply the deadman's twist (and integrate a simulated base).
  std::thread base_loop([&] {
    auto next = Clock::now();
    auto next_report = Clock::now();
    while (!g_stop) {
      next += base_period;
      std::this_thread::sleep_until(next);
      conav::clients::Deadman::Twist t;
      {
        const std::lock_guard lock(deadman_mutex);
        t = deadman.current(Clock::now());
      }
      const bool odometry_ok = sim != nullptr || fresh_odometry().has_value();
      if (!odometry_ok) t = {};
      base.command_twist(t.speed_mps, t.yaw_rate_radps);
      log.note(t.speed_mps, t.yaw_rate_radps,
               !odometry_ok ? "odometry stale"
               : t.expired  ? "deadman"
                            : "server");
      if (dds != nullptr && dds->rejected() > 0 && Clock::now() >= next_report) {
        report_refused();  // Every 10 s while there are any.
        next_report = Clock::now() + std::chrono::seconds(10);
      }
      if (sim != nullptr)
        sim->step(std::chrono::duration<double>(base_period).count(), Clock::now());
    }
    base.command_twist(0.0, 0.0);
  });

  std::uint64_t seq = 0;
  conav::clients::SampleReservoir round_trips_us;  // Bounded however long it runs.
  const auto open = [](conav::v1::CoNav::Stub& stub, grpc::ClientContext& ctx) {
    return stub.Robot(&ctx);
  };
  const auto stream_odometry = [&](auto& stream, grpc::ClientContext&) {
    bool streamed = false;
    auto next = Clock::now();
    while (!g_stop) {
      next += std::chrono::microseconds(1'000'000 / rate_hz);
      std::this_thread::sleep_until(next);
      const auto odom = fresh_odometry();
      if (!odom) continue;  // None yet, or stale: nothing true to report.
      conav::v1::RobotState state;
      state.set_seq(++seq);
      *state.mutable_pose() =
          conav::convert::to_proto(conav::clients::odom_to_map(origin, odom->pose));
      state.set_speed_mps(odom->speed_mps);
      state.set_yaw_rate_radps(odom->yaw_rate_radps);
      conav::v1::DriveCommand cmd;
      const auto sent = Clock::now();
      if (!stream.Write(state) || !stream.Read(&cmd)) break;
      // Odometry in -> drive command back: the robot's side of the chain.
      round_trips_us.add(std::chrono::duration<double, std::micro>(Clock::now() - sent).count());
      streamed = true;
      if (drive_log) {
        std::fprintf(drive_log.get(),
                     "{\"t_s\":%.6f,\"speed_mps\":%.6f,\"yaw_rate_radps\":%.6f,"
                     "\"pilot_stale\":%s,\"rejected\":%s,\"pilot_seq\":%llu,"
                     "\"pilot_stamp_s\":%.6f,\"shielded\":%s,\"held\":%s}\n",
                     std::chrono::duration<double>(Clock::now().time_since_epoch()).count(),
                     cmd.speed_mps(), cmd.yaw_rate_radps(), cmd.pilot_stale() ? "true" : "false",
                     cmd.rejected() ? "true" : "false",
                     static_cast<unsigned long long>(cmd.pilot_seq()), cmd.pilot_stamp_s(),
                     cmd.shielded() ? "true" : "false", cmd.held() ? "true" : "false");
      }
      const std::lock_guard lock(deadman_mutex);
      deadman.on_command(cmd.rejected() ? 0.0 : cmd.speed_mps(),
                         cmd.rejected() ? 0.0 : cmd.yaw_rate_radps(), Clock::now());
    }
    return streamed;
  };
  std::thread laser_loop;
  conav::clients::LaserLinkCounts laser_counts;
  if (laser) {
    laser_loop = std::thread([&] {
      conav::clients::SensedObstacles sensed(laser_pose);
      auto stub = conav::v1::CoNav::NewStub(channel);
      laser_counts = conav::clients::relay_scans(
          *laser, sensed,
          [&]() -> std::optional<conav::geometry::Pose2> {
            const auto odom = fresh_odometry();
            if (!odom) return std::nullopt;
            return conav::clients::odom_to_map(origin, odom->pose);
          },
          *stub, session, token, g_stop);
    });
  }
  conav::clients::run_session_stream(channel, {session, token}, g_stop, "conav-robot", open,
                                     stream_odometry);
  if (laser_loop.joinable()) laser_loop.join();
  base_loop.join();
  if (laser) {
    std::printf(
        "conav-robot: laser: %llu scans sent as sensed obstacles (%llu accepted, %llu "
        "failed), %llu skipped for stale odometry, %llu refused as malformed\n",
        static_cast<unsigned long long>(laser_counts.scans),
        static_cast<unsigned long long>(laser_counts.sent),
        static_cast<unsigned long long>(laser_counts.failed),
        static_cast<unsigned long long>(laser_counts.skipped),
        static_cast<unsigned long long>(laser->rejected()));
  }
  report_refused();
  std::printf("conav-robot: odometry -> drive command %s\n",
              conav::clients::latency_summary(round_trips_us).c_str());
  return 0;
}
