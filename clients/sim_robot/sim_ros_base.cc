#include "clients/sim_robot/sim_ros_base.h"

#include "clients/sim_robot/sim_localization.h"

#include <cmath>
#include <cstdio>
#include <deque>
#include <optional>
#include <random>
#include <stdexcept>
#include <thread>

#include "devices/dds/ros2_conversions.h"
#include "devices/dds/ros2_entities.h"
#include "devices/sim/jpeg_codec.h"
#include "devices/sim/sim_robot_base.h"
#include "ros2_messages.h"
#include "server/config/map_yaml.h"
#include "server/config/pose_text.h"
#include "server/core/geometry/distance_field.h"
#include "server/core/geometry/scenario.h"
#include "server/core/sensing/camera_simulator.h"
#include "server/core/sensing/scan_simulator.h"

namespace conav::clients {
namespace {

/// A writer with a sensor's QoS: best effort, keep-last 1.
dds_entity_t sensor_writer(dds_entity_t participant, dds_entity_t topic) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  const dds_entity_t w = dds_create_writer(participant, topic, q, nullptr);
  dds_delete_qos(q);
  return devices::dds::checked(w, "writer");
}

/// One frame of the forward camera at the robot's true pose, its capture time (Unix, µs)
/// painted in and in its header, as JPEG.
void write_camera_frame(dds_entity_t writer, const std::vector<geometry::Circle>& seen,
                        const geometry::Bounds& walls, const geometry::Pose2& robot,
                        const sensing::CameraModel& model, const geometry::OccupancyGrid* grid) {
  const auto captured = std::chrono::system_clock::now();
  sensing::RgbImage image = sensing::render_camera(seen, walls, robot, model, grid);
  const auto us =
      std::chrono::duration_cast<std::chrono::microseconds>(captured.time_since_epoch()).count();
  sensing::paint_time_strip(image, static_cast<std::uint64_t>(us));
  std::string jpeg = devices::encode_jpeg(image);
  sensor_msgs_msg_dds__CompressedImage_ msg{};
  msg.header.stamp.sec = static_cast<std::int32_t>(us / 1'000'000);
  msg.header.stamp.nanosec = static_cast<std::uint32_t>((us % 1'000'000) * 1000);
  msg.header.frame_id = const_cast<char*>("camera");
  msg.format = const_cast<char*>("jpeg");
  msg.data._buffer = reinterpret_cast<std::uint8_t*>(jpeg.data());
  msg.data._length = static_cast<std::uint32_t>(jpeg.size());
  msg.data._maximum = msg.data._length;
  msg.data._release = false;
  dds_write(writer, &msg);
}

}  // namespace

void add_sim_robot_flags(CLI::App& app, SimRobotOptions& o) {
  app.add_option("--odom-topic", o.odom_topic, "Odometry topic")->capture_default_str();
  app.add_option("--cmd-vel-topic", o.cmd_topic, "Twist topic")->capture_default_str();
  app.add_option("--cmd-vel-type", o.cmd_vel_type,
                 "twist, or twist-stamped (geometry_msgs/TwistStamped, judged by its stamp)")
      ->capture_default_str()
      ->check(CLI::IsMember({"twist", "twist-stamped"}));
  app.add_option("--cmd-vel-timeout-ms", o.cmd_vel_timeout_ms,
                 "With twist-stamped: a command stamped longer ago than this is refused, as "
                 "diff_drive_controller's cmd_vel_timeout")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  app.add_option("--rate-hz", o.rate_hz, "Odometry rate")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  app.add_option("--world", o.world_file,
                 "A map file (the --map format, plus moving_obstacles) whose obstacles the laser "
                 "sees; without it there is no laser");
  app.add_option("--scenario", o.scenario,
                 "A built-in scenario (default, trap) as the world, as conav-ctl create-session "
                 "and conav-sim plan know it (the world's start is the scenario's)")
      ->excludes("--world");
  app.add_option("--scan-topic", o.scan_topic, "With --world: sensor_msgs/LaserScan topic")
      ->capture_default_str();
  app.add_option("--scan-hz", o.scan_hz, "With --world: scans per second")
      ->capture_default_str()
      ->check(CLI::Range(1, 50));
  app.add_option("--laser-pose", o.laser_pose_text, "The laser's pose x,y,theta on the base")
      ->capture_default_str();
  app.add_option("--odom-origin", o.origin_text,
                 "Pose x,y,theta of the odom frame in the world; default: the world's start");
  app.add_flag("--publish-tf", o.publish_tf,
               "Publish /tf as odometry and a localizer would: odom -> base_link at the "
               "odometry's rate, map -> odom (which corrects the drift) at 10 Hz");
  app.add_option("--odom-drift", o.odom_drift_m_per_m,
                 "The odometry drifts sideways this much (m) for every metre driven")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--odom-drift-rad", o.odom_drift_rad_per_m,
                 "The odometry's heading drifts this much (rad) for every metre driven")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--map-topic", o.map_topic,
                 "With a grid (map_server) world: nav_msgs/OccupancyGrid topic it is published "
                 "on, reliable and transient local as map_server does")
      ->capture_default_str();
  app.add_option("--camera-topic", o.camera_topic,
                 "With --world: publish what a forward camera on the robot sees, as JPEG "
                 "sensor_msgs/CompressedImage (best effort, as image_transport's compressed "
                 "publisher), its capture time painted in its top-left corner; empty: none");
  app.add_option("--camera-hz", o.camera_hz, "Camera frames per second")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 60.0));
  app.add_option("--camera-width", o.camera_width, "Camera image width (px)")
      ->capture_default_str()
      ->check(CLI::Range(256, 1920));
  app.add_option("--camera-height", o.camera_height, "Camera image height (px)")
      ->capture_default_str()
      ->check(CLI::Range(64, 1080));
  app.add_option("--kidnap-after-m", o.kidnap_after_m,
                 "After so many metres driven, carry the robot back 0.7 m along its track "
                 "without its wheels turning (a kidnapped robot): the odometry does not see it, "
                 "map -> odom on /tf jumps to put it right (a relocalization); 0: never")
      ->check(CLI::Range(0.0, 1e6));
}

int run_sim_robot(const SimRobotOptions& o, const std::atomic<bool>& stop) {
  std::optional<conav::config::MapDocument> world;
  conav::geometry::Pose2 laser_pose, origin;
  laser_pose = conav::config::parse_pose_text(o.laser_pose_text);
  if (!o.world_file.empty()) world = conav::config::load_world_file(o.world_file);
  if (!o.scenario.empty()) {
    const conav::geometry::Scenario s = conav::geometry::builtin_scenario(o.scenario);
    world = conav::config::MapDocument{s.name, s.map, s.start, s.goal, {}};
  }
  if (world && world->start) origin = *world->start;
  if (!o.origin_text.empty()) origin = conav::config::parse_pose_text(o.origin_text);
  namespace dds = conav::devices::dds;
  const bool stamped = o.cmd_vel_type == "twist-stamped";
  const conav::geometry::OccupancyGrid* grid =
      world && world->map.grid ? &world->map.grid->grid() : nullptr;
  dds_entity_t p = 0, writer = 0, reader = 0, scan_writer = 0, tf_writer = 0, map_writer = 0;
  dds_entity_t camera_writer = 0;
  const bool camera = world && !o.camera_topic.empty();
  try {
    p = dds::checked(dds_create_participant(DDS_DOMAIN_DEFAULT, nullptr, nullptr), "participant");
    // As a ROS 2 driver: reliable both ways.
    writer = dds::make_ros_writer(
        p, dds::make_ros_topic(p, &nav_msgs_msg_dds__Odometry__desc, o.odom_topic));
    reader = dds::make_ros_reader(
        p,
        dds::make_ros_topic(p,
                            stamped ? &geometry_msgs_msg_dds__TwistStamped__desc
                                    : &geometry_msgs_msg_dds__Twist__desc,
                            o.cmd_topic),
        true);
    if (o.publish_tf) {
      tf_writer = dds::make_ros_writer(
          p, dds::make_ros_topic(p, &tf2_msgs_msg_dds__TFMessage__desc, "/tf"));
    }
    // A lidar driver's sensor-data QoS, and image_transport's compressed publisher's over rmw:
    // best effort, the latest only.
    if (world) {
      scan_writer = sensor_writer(
          p, dds::make_ros_topic(p, &sensor_msgs_msg_dds__LaserScan__desc, o.scan_topic));
    }
    if (camera) {
      camera_writer = sensor_writer(
          p, dds::make_ros_topic(p, &sensor_msgs_msg_dds__CompressedImage__desc, o.camera_topic));
    }
    if (grid != nullptr) {
      map_writer = dds::make_map_writer(
          p, dds::make_ros_topic(p, &nav_msgs_msg_dds__OccupancyGrid__desc, o.map_topic));
      // Once: transient local keeps it for readers that come later, as map_server's.
      const nav_msgs_msg_dds__OccupancyGrid_ m = dds::to_ros(*grid, "map");
      dds::checked(dds_write(map_writer, &m), "write /map");
    }
  } catch (...) {
    if (p != 0) dds_delete(p);
    throw;
  }
  using dds::dds_topic_name;
  std::printf("conav-sim-robot: %s (%s) -> %s\n", dds_topic_name(o.cmd_topic).c_str(),
              stamped ? "TwistStamped" : "Twist", dds_topic_name(o.odom_topic).c_str());
  if (world) {
    std::printf("conav-sim-robot: world %s: %zu obstacles, %zu moving; laser on %s at %d Hz\n",
                o.world_file.empty() ? o.scenario.c_str() : o.world_file.c_str(),
                world->map.obstacles.size(), world->moving_obstacles.size(),
                dds_topic_name(o.scan_topic).c_str(), o.scan_hz);
  }
  if (camera) {
    std::printf("conav-sim-robot: camera %d x %d JPEG on %s at %g Hz\n", o.camera_width,
                o.camera_height, dds_topic_name(o.camera_topic).c_str(), o.camera_hz);
  }
  if (grid != nullptr) {
    std::printf("conav-sim-robot: grid %u x %u cells at %g m on %s\n", grid->width, grid->height,
                grid->resolution_m, dds_topic_name(o.map_topic).c_str());
  }
  std::fflush(stdout);

  conav::devices::SimRobotBase base({0, 0, 0}, {1.0, 2.5});
  // The world's clock starts with the base's first motion, so a moving obstacle meets the
  // robot at the same point of its drive in every run, however long the set-up took.
  std::optional<std::chrono::steady_clock::time_point> world_start;
  std::mt19937_64 rng(1);
  std::vector<conav::geometry::Circle> seen;
  const int ticks_per_scan = std::max(1, o.rate_hz / o.scan_hz);
  // Frames by the clock, not by ticks: a rate the loop's does not divide still comes out right
  // on average (each frame late by at most one tick, its painted capture time exact).
  const auto camera_period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / o.camera_hz));
  auto next_frame = std::chrono::steady_clock::now();
  conav::sensing::CameraModel camera_model;
  camera_model.width = o.camera_width;
  camera_model.height = o.camera_height;
  std::uint64_t frames = 0;
  std::uint64_t tick = 0;
  std::uint64_t accepted = 0, rejected = 0, stale = 0;
  auto last_command = std::chrono::steady_clock::now();
  const auto cmd_vel_timeout = std::chrono::milliseconds(o.cmd_vel_timeout_ms);
  const auto period = std::chrono::microseconds(1'000'000 / o.rate_hz);
  auto next = std::chrono::steady_clock::now();
  conav::clients::DriftingOdometry drifting(origin, o.odom_drift_m_per_m, o.odom_drift_rad_per_m);
  const int ticks_per_tf = std::max(1, o.rate_hz / 10);
  conav::geometry::Pose2 reported;
  // The true poses in the map every kTrackStepM driven, newest last: where a kidnapping
  // carries the robot back to.
  constexpr double kTrackStepM = 0.05;
  std::deque<conav::geometry::Pose2> track;
  double travelled_m = 0.0, tracked_at_m = 0.0;
  bool kidnapped = false;
  nav_msgs_msg_dds__Odometry_ out{};
  out.header.frame_id = const_cast<char*>("odom");
  out.child_frame_id = const_cast<char*>("base_link");
  while (!stop) {
    next += period;
    std::this_thread::sleep_until(next);
    const auto on_twist = [&](const geometry_msgs_msg_dds__Twist_& t) {
      if (!std::isfinite(t.linear.x) || !std::isfinite(t.angular.z)) {
        ++rejected;
        return;
      }
      ++accepted;
      last_command = std::chrono::steady_clock::now();
      base.command_twist(t.linear.x, t.angular.z);
      if (world && !world_start && (t.linear.x != 0.0 || t.angular.z != 0.0)) {
        world_start = std::chrono::steady_clock::now();
        // The steady clock (CLOCK_MONOTONIC), for whoever wants to know where things were.
        std::printf("conav-sim-robot: world clock started at t=%.6f\n",
                    std::chrono::duration<double>(world_start->time_since_epoch()).count());
        std::fflush(stdout);
      }
    };
    if (stamped) {
      dds::take_each<geometry_msgs_msg_dds__TwistStamped_>(reader, [&](const auto& t) {
        // A stamp 0 (never set) or older than the timeout: a command not to act on.
        if (!(dds::stamp_age_s(t.header.stamp) <= o.cmd_vel_timeout_ms / 1000.0)) {
          ++stale;
          return;
        }
        on_twist(t.twist);
      });
      // As the controller: no command fresh enough for the timeout, and the wheels stop.
      if (std::chrono::steady_clock::now() - last_command > cmd_vel_timeout) {
        base.command_twist(0.0, 0.0);
      }
    } else {
      dds::take_each<geometry_msgs_msg_dds__Twist_>(reader, on_twist);
    }
    base.step(std::chrono::duration<double>(period).count(), std::chrono::steady_clock::now());
    const auto odom = base.latest_odometry();  // The truth, in the true odom frame.
    const double moved_m =
        std::abs(odom->speed_mps) * std::chrono::duration<double>(period).count();
    drifting.travelled(moved_m);
    travelled_m += moved_m;
    if (travelled_m - tracked_at_m >= kTrackStepM || track.empty()) {
      tracked_at_m = travelled_m;
      track.push_back(drifting.in_map(odom->pose));
      if (track.size() > 64) track.pop_front();
    }
    if (o.kidnap_after_m > 0.0 && !kidnapped && travelled_m >= o.kidnap_after_m) {
      kidnapped = true;
      const std::size_t back = static_cast<std::size_t>(std::lround(kKidnapBackM / kTrackStepM));
      const conav::geometry::Pose2 to = track[track.size() > back ? track.size() - 1 - back : 0];
      drifting.kidnap(odom->pose, to);
      std::printf("conav-sim-robot: kidnapped after %.2f m: carried back to %.3f %.3f %.3f\n",
                  travelled_m, to.x, to.y, to.theta);
      std::fflush(stdout);
    }
    reported = drifting.reported(odom->pose);
    out.pose.pose.position.x = reported.x;
    out.pose.pose.position.y = reported.y;
    out.pose.pose.orientation = conav::devices::dds::quaternion_of(reported.theta);
    out.twist.twist.linear.x = odom->speed_mps;
    out.twist.twist.angular.z = odom->yaw_rate_radps;
    out.header.stamp = conav::devices::dds::ros_now();
    dds_write(writer, &out);
    ++tick;
    if (o.publish_tf) {
      dds::write_transform(tf_writer, "odom", "base_link", reported.x, reported.y, reported.theta);
      if (tick % static_cast<std::uint64_t>(ticks_per_tf) == 0) {
        const conav::geometry::Pose2 m = drifting.map_to_odom();
        dds::write_transform(tf_writer, "map", "odom", m.x, m.y, m.theta);
      }
    }
    const bool scan_due = world && tick % static_cast<std::uint64_t>(ticks_per_scan) == 0;
    const bool frame_due = camera && std::chrono::steady_clock::now() >= next_frame;
    if (scan_due || frame_due) {
      const double t_s =
          world_start
              ? std::chrono::duration<double>(std::chrono::steady_clock::now() - *world_start)
                    .count()
              : 0.0;
      seen = world->map.obstacles;
      for (const auto& m : world->moving_obstacles) seen.push_back(m.at(t_s));
    }
    if (frame_due) {
      next_frame += camera_period;
      if (next_frame < std::chrono::steady_clock::now())
        next_frame = std::chrono::steady_clock::now();
      write_camera_frame(camera_writer, seen, world->map.bounds, drifting.in_map(odom->pose),
                         camera_model, grid);
      ++frames;
    }
    if (scan_due) {
      const auto laser = conav::geometry::compose(drifting.in_map(odom->pose), laser_pose);
      const conav::sensing::LaserScan scan =
          conav::sensing::simulate_scan(seen, world->map.bounds, laser, {}, rng, grid);
      const sensor_msgs_msg_dds__LaserScan_ msg =
          conav::devices::dds::to_ros(scan, 1.0 / o.scan_hz);
      dds_write(scan_writer, &msg);
    }
  }
  // Where it really is, and where its odometry alone (through the origin) says it is.
  const auto last = base.latest_odometry();
  const conav::geometry::Pose2 truth = drifting.in_map(last->pose);
  const conav::geometry::Pose2 by_odometry = compose(origin, reported);
  std::printf("conav-sim-robot: true pose %.4f %.4f %.4f; by odometry alone %.4f %.4f %.4f\n",
              truth.x, truth.y, truth.theta, by_odometry.x, by_odometry.y, by_odometry.theta);
  if (camera) {
    std::printf("conav-sim-robot: camera frames %llu\n", static_cast<unsigned long long>(frames));
  }
  std::printf("conav-sim-robot: twists accepted %llu, rejected %llu, stale %llu\n",
              static_cast<unsigned long long>(accepted), static_cast<unsigned long long>(rejected),
              static_cast<unsigned long long>(stale));
  dds_delete(p);
  return 0;
}

}  // namespace conav::clients
