#include "server/mcap/ros2_profile_writer.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "foxglove/CompressedImage.pb.h"
#include "server/mcap/ros2_schemas.h"

namespace conav::mcap {
namespace {

using namespace ros2;

template <class M>
M parse(Topic topic, std::string_view data) {
  M m;
  if (!m.ParseFromArray(data.data(), static_cast<int>(data.size()))) {
    throw std::runtime_error(std::string("a ") + topic_name(topic) + " message does not decode");
  }
  return m;
}

Header header(std::uint64_t ns, const char* frame) { return {ns, frame}; }

/// rosbag2's YAML for one QoS profile (its version 9 form: policies by name; durations
/// sec/nsec, RMW's "infinite" as rosbag2 writes it).
std::string qos_yaml(int depth, bool transient_local, const std::string& indent) {
  const std::string infinite = indent + "    sec: 9223372036\n" + indent + "    nsec: 854775807\n";
  std::ostringstream y;
  y << indent << "- history: keep_last\n"
    << indent << "  depth: " << depth << "\n"
    << indent << "  reliability: reliable\n"
    << indent << "  durability: " << (transient_local ? "transient_local" : "volatile") << "\n"
    << indent << "  deadline:\n"
    << infinite << indent << "  lifespan:\n"
    << infinite << indent << "  liveliness: automatic\n"
    << indent << "  liveliness_lease_duration:\n"
    << infinite << indent << "  avoid_ros_namespace_conventions: false\n";
  return y.str();
}

/// What a ROS 2 publisher of the topic would offer: latched for the map (map_server's), a
/// deeper queue for /tf (tf2's), KEEP_LAST 10 otherwise.
std::string qos_of(const std::string& topic, const std::string& indent) {
  if (topic == kRos2MapTopic) return qos_yaml(1, true, indent);
  return qos_yaml(topic == kRos2TfTopic ? 100 : 10, false, indent);
}

Pose pose_of(const v1::Pose2D& p) { return {p.x_m(), p.y_m(), 0.0, p.theta_rad()}; }

}  // namespace

Ros2ProfileWriter::Ros2ProfileWriter(const std::string& path, const RecordingOptions& options,
                                     const StringMap& session)
    : options_(options),
      writer_(path, McapWriter::Options{.profile = "ros2", .library = "conav"}),
      path_(path) {
  writer_.add_metadata("conav.session", session);
}

void Ros2ProfileWriter::out(const char* topic, const char* type, std::uint64_t log_ns,
                            const std::string& cdr) {
  auto it = channels_.find(topic);
  if (it == channels_.end()) {
    auto schema = schemas_.find(type);
    if (schema == schemas_.end()) {
      schema = schemas_.emplace(type, writer_.add_schema(type, "ros2msg", ros2msg_definition(type)))
                   .first;
    }
    Channel c;
    c.type = type;
    c.id =
        writer_.add_channel(schema->second, topic, "cdr",
                            {{"offered_qos_profiles", qos_of(topic, "")}, {"topic_type_hash", ""}});
    it = channels_.emplace(topic, c).first;
  }
  writer_.write(it->second.id, log_ns, log_ns, cdr);
  ++it->second.count;
  first_ns_ = messages_ == 0 ? log_ns : std::min(first_ns_, log_ns);
  last_ns_ = std::max(last_ns_, log_ns);
  ++messages_;
}

void Ros2ProfileWriter::write(Topic topic, std::uint64_t ns, std::string_view data) {
  switch (topic) {
    case Topic::kRobotState: {
      const auto s = parse<v1::RobotState>(topic, data);
      Odometry o;
      o.header = header(ns, kRos2MapFrame);
      o.child_frame_id = kRos2BaseFrame;
      o.pose = pose_of(s.pose());
      o.linear_x = s.speed_mps();
      o.angular_z = s.yaw_rate_radps();
      out(kRos2OdomTopic, "nav_msgs/msg/Odometry", ns, encode(o));
      out(kRos2TfTopic, "tf2_msgs/msg/TFMessage", ns,
          encode_tf({{o.header, kRos2BaseFrame, o.pose}}));
      break;
    }
    case Topic::kDrive: {
      const auto d = parse<v1::DriveCommand>(topic, data);
      // A point robot's command is a planar velocity in the map frame; a unicycle's a
      // speed and a yaw rate in its own.
      Twist t{d.speed_mps(), 0.0, d.yaw_rate_radps()};
      if (d.has_velocity_mps()) t = {d.velocity_mps().x(), d.velocity_mps().y(), 0.0};
      if (options_.cmd_vel_stamped) {
        out(kRos2CmdVelTopic, "geometry_msgs/msg/TwistStamped", ns,
            encode(TwistStamped{header(ns, kRos2BaseFrame), t}));
      } else {
        out(kRos2CmdVelTopic, "geometry_msgs/msg/Twist", ns, encode(t));
      }
      break;
    }
    case Topic::kPilotCommand: {
      const auto c = parse<v1::PilotCommand>(topic, data);
      TwistStamped t{header(ns, kRos2BaseFrame), {c.speed_mps(), 0.0, c.yaw_rate_radps()}};
      if (c.has_velocity_mps()) {
        t = {header(ns, kRos2MapFrame), {c.velocity_mps().x(), c.velocity_mps().y(), 0.0}};
      }
      out(kRos2PilotTopic, "geometry_msgs/msg/TwistStamped", ns, encode(t));
      break;
    }
    case Topic::kGuidance: {
      const auto g = parse<v1::GuidanceReply>(topic, data);
      out(kRos2ForceTopic, "geometry_msgs/msg/WrenchStamped", ns,
          encode(WrenchStamped{header(ns, kRos2MapFrame), g.force_n().x(), g.force_n().y()}));
      break;
    }
    case Topic::kPath: {
      const auto p = parse<v1::TreeResponse>(topic, data);
      Path path{header(ns, kRos2MapFrame), {}};
      for (const v1::Pose2D& q : p.path()) path.poses.push_back(pose_of(q));
      out(kRos2PathTopic, "nav_msgs/msg/Path", ns, encode(path));
      break;
    }
    case Topic::kTree: {
      const auto t = parse<v1::TreeResponse>(topic, data);
      Marker m;
      m.header = header(ns, kRos2MapFrame);
      m.ns = "tree";
      m.type = Marker::kLineList;
      m.scale = {0.01, 0, 0};
      m.color = {0.5f, 0.5f, 0.5f, 0.35f};  // Faint: the tree is background.
      for (const v1::TreeNode& n : t.nodes()) {
        for (int i = 1; i < n.edge_size(); ++i) {
          m.points.push_back({n.edge(i - 1).x_m(), n.edge(i - 1).y_m(), 0});
          m.points.push_back({n.edge(i).x_m(), n.edge(i).y_m(), 0});
        }
      }
      out(kRos2TreeTopic, "visualization_msgs/msg/MarkerArray", ns, encode_markers({m}));
      break;
    }
    case Topic::kObstacles: {
      const auto o = parse<v1::UpdateObstaclesRequest>(topic, data);
      (o.sensed() ? sensed_ : given_).assign(o.obstacles().begin(), o.obstacles().end());
      write_obstacles(ns);
      break;
    }
    case Topic::kMap: {
      map_ = parse<v1::Map>(topic, data);
      if (map_.has_grid() && !map_.grid().cells().empty()) {
        const v1::OccupancyGrid& g = map_.grid();
        OccupancyGrid grid;
        grid.header = header(ns, kRos2MapFrame);
        grid.resolution = static_cast<float>(g.resolution_m());
        grid.width = g.width();
        grid.height = g.height();
        grid.origin = pose_of(g.origin());
        grid.data = g.cells();  // 255 (unknown) is int8's -1, as nav_msgs has it.
        out(kRos2MapTopic, "nav_msgs/msg/OccupancyGrid", ns, encode(grid));
        map_.mutable_grid()->clear_cells();  // Written; the obstacles need only the rest.
      }
      write_obstacles(ns);
      break;
    }
    case Topic::kScan: {
      // The scan in a frame of its own, placed in the map where the robot had the laser
      // then: exact, where base_link -> laser would leave the pose to TF's interpolation.
      const auto v = parse<v1::LaserScan>(topic, data);
      out(kRos2TfTopic, "tf2_msgs/msg/TFMessage", ns,
          encode_tf({{header(ns, kRos2MapFrame), kRos2LaserFrame, pose_of(v.laser_pose())}}));
      LaserScan scan;
      scan.header = header(ns, kRos2LaserFrame);
      scan.angle_min = static_cast<float>(v.angle_min_rad());
      scan.angle_increment = static_cast<float>(v.angle_increment_rad());
      scan.angle_max = static_cast<float>(
          v.angle_min_rad() + v.angle_increment_rad() * std::max(0, v.ranges_m_size() - 1));
      scan.range_min = static_cast<float>(v.range_min_m());
      scan.range_max = static_cast<float>(v.range_max_m());
      scan.ranges.assign(v.ranges_m().begin(), v.ranges_m().end());
      out(kRos2ScanTopic, "sensor_msgs/msg/LaserScan", ns, encode(scan));
      break;
    }
    case Topic::kCamera: {
      const auto image = parse<foxglove::CompressedImage>(topic, data);
      CompressedImage out_image;
      out_image.header = header(ns, kRos2CameraFrame);
      out_image.format = image.format();
      out_image.data = image.data();
      out(kRos2CameraTopic, "sensor_msgs/msg/CompressedImage", ns, encode(out_image));
      break;
    }
    case Topic::kSnapshot:
      break;  // No ROS counterpart (the operator page's).
  }
}

void Ros2ProfileWriter::write_obstacles(std::uint64_t ns) {
  std::vector<Marker> markers;
  Marker clear;  // RViz and Foxglove drop what the last array showed.
  clear.header = header(ns, kRos2MapFrame);
  clear.action = Marker::kDeleteAll;
  markers.push_back(clear);
  Marker bounds;
  bounds.header = clear.header;
  bounds.ns = kBoundsNs;
  bounds.type = Marker::kLineStrip;
  bounds.scale = {0.02, 0, 0};
  bounds.color = {0.2f, 0.2f, 0.2f, 1.0f};
  for (const auto& [x, y] : {std::pair{map_.x_min_m(), map_.y_min_m()},
                             {map_.x_max_m(), map_.y_min_m()},
                             {map_.x_max_m(), map_.y_max_m()},
                             {map_.x_min_m(), map_.y_max_m()},
                             {map_.x_min_m(), map_.y_min_m()}}) {
    bounds.points.push_back({x, y, 0});
  }
  markers.push_back(bounds);
  auto cylinder = [&](const char* ns_name, int id, const v1::Circle& c, Color color) {
    Marker m;
    m.header = clear.header;
    m.ns = ns_name;
    m.id = id;
    m.type = Marker::kCylinder;
    m.pose = {c.x_m(), c.y_m(), 0.25, 0};
    m.scale = {2 * c.radius_m(), 2 * c.radius_m(), 0.5};
    m.color = color;
    markers.push_back(m);
  };
  int id = 0;
  for (const v1::Circle& c : map_.obstacles()) cylinder(kMapNs, id++, c, {0.3f, 0.3f, 0.3f, 1});
  for (const v1::DynamicObstacle& d : given_) {
    cylinder(kGivenNs, static_cast<int>(d.id()), d.circle(), {0.9f, 0.5f, 0.1f, 1});
  }
  id = 0;
  for (const v1::DynamicObstacle& d : sensed_) {
    cylinder(kSensedNs, id++, d.circle(), {0.8f, 0.1f, 0.1f, 0.8f});
  }
  out(kRos2ObstaclesTopic, "visualization_msgs/msg/MarkerArray", ns, encode_markers(markers));
}

void Ros2ProfileWriter::close() {
  // The bag's metadata as rosbag2 (Jazzy) serializes it for its own record: what
  // `ros2 bag info` shows and what its reader decodes before it reads the channels.
  const std::uint64_t duration = messages_ > 0 ? last_ns_ - first_ns_ : 0;
  const std::string file = path_.substr(path_.find_last_of('/') + 1);
  std::ostringstream y;
  y << "version: 9\nstorage_identifier: mcap\nduration:\n  nanoseconds: " << duration
    << "\nstarting_time:\n  nanoseconds_since_epoch: " << first_ns_
    << "\nmessage_count: " << messages_ << "\ntopics_with_message_count:\n";
  if (channels_.empty()) y << "  []\n";
  for (const auto& [topic, c] : channels_) {
    y << "  - topic_metadata:\n      name: " << topic << "\n      type: " << c.type
      << "\n      serialization_format: cdr\n      offered_qos_profiles:\n"
      << qos_of(topic, "        ") << "      type_description_hash: \"\"\n"
      << "    message_count: " << c.count << "\n";
  }
  y << "compression_format: \"\"\ncompression_mode: \"\"\nrelative_file_paths:\n  - " << file
    << "\nfiles:\n  - path: " << file
    << "\n    starting_time:\n      nanoseconds_since_epoch: " << first_ns_
    << "\n    duration:\n      nanoseconds: " << duration << "\n    message_count: " << messages_
    << "\ncustom_data: {}\nros_distro: " << options_.ros_distro << "\n";
  writer_.add_metadata("rosbag2",
                       {{"serialized_metadata", y.str()}, {"ROS_DISTRO", options_.ros_distro}});
  writer_.close();
}

}  // namespace conav::mcap
