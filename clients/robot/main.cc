// conav-robot: streams a base's odometry into a session's Robot stream and drives the base
// with the commands it gets back (OdometryStream). Its own BaseHold stops the base when no
// fresh command has come within the deadman's timeout or the odometry goes stale; it
// reconnects with backoff and resumes, and stops on answers retrying cannot change. With a
// ROS 2 base (--base dds) it also reads the laser (sensor_msgs/LaserScan on /scan) and sends
// what it sees to the session as sensed obstacles, from a thread of its own (laser_link); with
// --map-topic it uploads the robot's map (map_link); with --camera-topic it sends the camera's
// frames to the session (camera_link).
#include <csignal>
#include <cstdio>
#include <memory>
#include <thread>

#include "clients/common/command_line.h"
#include "clients/common/session_stream_loop.h"
#include "clients/robot/base_hold.h"
#include "clients/robot/camera_link.h"
#include "clients/robot/laser_link.h"
#include "clients/robot/map_link.h"
#include "clients/robot/odometry_stream.h"
#include "clients/robot/robot_devices.h"
#include "clients/robot/robot_options.h"
#include "proto/convert/wire_limits.h"
#include "server/config/pose_text.h"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  using namespace conav::clients;
  CLI::App app{"conav-robot: a robot base's link to a conav-server session"};
  RobotOptions o;
  add_robot_flags(app, o);
  if (const auto code = parse_command_line(app, argc, argv, "conav-robot")) return *code;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> drive_log(nullptr, &std::fclose);
  std::shared_ptr<grpc::Channel> channel;
  conav::geometry::Pose2 origin, laser_pose;
  RobotDevices d;
  try {
    if (!o.drive_log_path.empty()) {
      drive_log.reset(std::fopen(o.drive_log_path.c_str(), "w"));
      if (!drive_log) throw std::runtime_error("cannot write --drive-log " + o.drive_log_path);
    }
    laser_pose = conav::config::parse_pose_text(o.laser_pose_text);
    channel = connect(o.connection);
    origin = odom_origin(channel, o.session, o.token, o.origin_text);
    if (o.pose_source == "tf") origin = {};  // TF gives the pose in the map already.
    d = open_robot_devices(o, laser_pose);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav-robot: error: %s\n", e.what());
    return 2;
  }
  BaseHold hold(std::chrono::milliseconds(o.deadman_ms),
                std::chrono::milliseconds(o.odom_timeout_ms));
  std::thread base_loop([&] {
    run_base_loop(
        *d.base, hold, d.period(), [&] { return d.odometry_stamp(); }, [&] { d.tick(); }, g_stop);
  });
  std::thread map_loop;
  MapLinkCounts map_counts;
  std::unique_ptr<conav::devices::dds::DdsMapListener> maps;
  const auto map_stub = conav::v1::CoNav::NewStub(channel);
  if (!o.map_topic.empty()) {
    try {
      maps = std::make_unique<conav::devices::dds::DdsMapListener>(o.map_topic);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "conav-robot: error: %s\n", e.what());
      g_stop = true;
      base_loop.join();
      return 2;
    }
    map_loop = std::thread(
        [&] { map_counts = relay_maps(*maps, *map_stub, o.connection.api_key, g_stop); });
  }
  std::thread laser_loop;
  LaserLinkCounts laser_counts;
  if (d.laser)
    laser_loop = std::thread([&] {
      laser_counts = relay_laser(*d.laser, laser_pose, *d.base, hold, origin, channel, o.session,
                                 o.token, o.scan_to_server_hz, g_stop);
    });
  std::thread camera_loop;
  CameraLinkCounts camera_counts;
  std::unique_ptr<conav::devices::dds::DdsCamera> camera;
  if (!o.camera_topic.empty()) {
    try {
      camera = std::make_unique<conav::devices::dds::DdsCamera>(
          o.camera_topic, conav::convert::kMaxCameraFrameBytes);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "conav-robot: error: %s\n", e.what());
      g_stop = true;
      base_loop.join();
      if (map_loop.joinable()) map_loop.join();
      if (laser_loop.joinable()) laser_loop.join();
      return 2;
    }
    std::printf("conav-robot: camera: %s to the session, at most %g frames/s and %g kbit/s\n",
                o.camera_topic.c_str(), o.camera_max_fps, o.camera_max_kbps);
    std::fflush(stdout);
    camera_loop = std::thread([&] {
      camera_counts = relay_camera(*camera, channel, o.session, o.token,
                                   {o.camera_max_fps, o.camera_max_kbps}, g_stop);
    });
  }
  OdometryStream stream(*d.base, hold, origin, o.rate_hz, drive_log.get(), g_stop);
  const auto open = [](conav::v1::CoNav::Stub& stub, grpc::ClientContext& ctx) {
    return stub.Robot(&ctx);
  };
  const grpc::Status refused = run_session_stream(channel, {o.session, o.token}, g_stop,
                                                  "conav-robot", open, std::ref(stream));
  g_stop = true;  // The base's loop stops the base; the laser's loop ends.
  if (laser_loop.joinable()) laser_loop.join();
  if (camera_loop.joinable()) camera_loop.join();
  if (map_loop.joinable()) map_loop.join();
  base_loop.join();
  if (d.laser) print_laser_counts(laser_counts, *d.laser);
  if (camera) print_camera_counts(camera_counts, *camera);
  d.report_refused();
  if (maps) {
    std::printf("conav-robot: %s: %llu maps uploaded, %llu failed, %llu refused\n",
                o.map_topic.c_str(), static_cast<unsigned long long>(map_counts.uploaded),
                static_cast<unsigned long long>(map_counts.failed),
                static_cast<unsigned long long>(maps->rejected()));
  }
  std::printf("conav-robot: odometry -> drive command %s\n",
              latency_summary(stream.round_trips_us()).c_str());
  return refused.ok() ? 0 : 2;
}
