// The ros2 profile: CDR as ROS 2 lays it out, rosbag2's schemas and records, and a ros2
// recording read back as conav's own messages (replay, convert). Byte-for-byte agreement
// with ROS 2's own serializer is the integration tests' (npm @foxglove/rosmsg2-serialization).
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "conav/v1/conav.pb.h"
#include "foxglove/CompressedImage.pb.h"
#include "server/mcap/mcap_reader.h"
#include "server/mcap/recording_writer.h"
#include "server/mcap/replay.h"
#include "server/mcap/ros2_messages.h"
#include "server/mcap/ros2_reading.h"
#include "server/mcap/ros2_schemas.h"

namespace conav::mcap {
namespace {

std::string temp_file(const std::string& name) {
  static const std::filesystem::path dir = [] {
    auto d =
        std::filesystem::temp_directory_path() / ("conav_ros2_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return (dir / name).string();
}

TEST(CdrTest, AStampedWrenchIsLaidOutAsRos2DoesAlignedFromTheEncapsulationHeader) {
  const std::string b = ros2::encode(ros2::WrenchStamped{{1'500'000'000, "map"}, 3.0, -4.0});
  // Header (00 01 00 00), sec 1, nanosec 5e8, "map" with its NUL counted: 16 bytes, so the
  // first double is aligned already; six doubles follow.
  ASSERT_EQ(b.size(), 4u + 16u + 48u);
  EXPECT_EQ(b.substr(0, 4), std::string("\x00\x01\x00\x00", 4));
  EXPECT_EQ(b.substr(4, 4), std::string("\x01\x00\x00\x00", 4));
  EXPECT_EQ(b.substr(8, 4), std::string("\x00\x65\xcd\x1d", 4));  // 500,000,000
  EXPECT_EQ(b.substr(12, 8), std::string("\x04\x00\x00\x00map\x00", 8));
  const ros2::WrenchStamped back = ros2::decode_wrench_stamped(b);
  EXPECT_EQ(back.header.stamp_ns, 1'500'000'000u);
  EXPECT_EQ(back.header.frame_id, "map");
  EXPECT_EQ(back.force_x, 3.0);
  EXPECT_EQ(back.force_y, -4.0);
}

TEST(CdrTest, AStringThatEndsOffAlignmentIsPaddedBeforeTheNextDouble) {
  ros2::Odometry o;
  o.header = {7, "map"};
  o.child_frame_id = "base_link";  // 4 + 10 bytes: the pose starts 2 bytes of padding later.
  o.pose = {1.0, 2.0, 0.0, 0.5};
  o.linear_x = 0.3;
  o.angular_z = -0.1;
  const std::string b = ros2::encode(o);
  EXPECT_EQ(b.size(), 4u + 16u + 14u + 2u + 56u + 288u + 48u + 288u);
  const ros2::Odometry back = ros2::decode_odometry(b);
  EXPECT_EQ(back.child_frame_id, "base_link");
  EXPECT_EQ(back.pose.x, 1.0);
  EXPECT_NEAR(back.pose.yaw, 0.5, 1e-12);
  EXPECT_EQ(back.linear_x, 0.3);
  EXPECT_EQ(back.angular_z, -0.1);
}

TEST(CdrTest, EveryTypeComesBackAndATruncatedOrForeignMessageIsRefused) {
  ros2::Marker m;
  m.ns = "map";
  m.id = 4;
  m.type = ros2::Marker::kLineList;
  m.points = {{1, 2, 0}, {3, 4, 0}};
  m.color = {0.1f, 0.2f, 0.3f, 0.4f};
  const std::string markers = ros2::encode_markers({m, m});
  const auto back = ros2::decode_markers(markers);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].ns, "map");
  EXPECT_EQ(back[1].id, 4);
  ASSERT_EQ(back[1].points.size(), 2u);
  EXPECT_EQ(back[1].points[1].y, 4.0);
  EXPECT_EQ(back[1].color.b, 0.3f);

  ros2::OccupancyGrid g;
  g.resolution = 0.05f;
  g.width = 3;
  g.height = 2;
  g.origin = {-1, -2, 0, 0.25};
  g.data = std::string("\x00\x64\xff\x00\x00\x64", 6);
  const ros2::OccupancyGrid gb = ros2::decode_occupancy_grid(ros2::encode(g));
  EXPECT_EQ(gb.width, 3u);
  EXPECT_EQ(gb.data, g.data);
  EXPECT_NEAR(gb.origin.yaw, 0.25, 1e-12);

  ros2::Path p;
  p.header.frame_id = "map";
  p.poses = {{1, 1, 0, 0}, {2, 2, 0, 1}};
  EXPECT_EQ(ros2::decode_path(ros2::encode(p)).poses.size(), 2u);
  ros2::Transform transform;
  transform.header.frame_id = "map";
  transform.child_frame_id = "base_link";
  transform.pose = {1, 2, 0, 3};
  const auto tf = ros2::decode_tf(ros2::encode_tf({transform}));
  ASSERT_EQ(tf.size(), 1u);
  EXPECT_EQ(tf[0].child_frame_id, "base_link");
  EXPECT_NEAR(tf[0].pose.yaw, 3.0, 1e-12);
  const ros2::TwistStamped t{{9, "base_link"}, {0.5, 0, 0.2}};
  EXPECT_EQ(ros2::decode_twist_stamped(ros2::encode(t)).twist.angular_z, 0.2);
  EXPECT_EQ(ros2::decode_twist(ros2::encode(t.twist)).linear_x, 0.5);

  ros2::LaserScan scan;
  scan.header = {7, "laser"};
  scan.angle_min = -1.5f;
  scan.angle_max = 1.5f;
  scan.angle_increment = 0.75f;
  scan.range_max = 8.0f;
  scan.ranges = {1, 2, 3, 4, 5};
  const std::string scan_cdr = ros2::encode(scan);
  // Header (4 + 4 + 4 + "laser\0" = 18, padded to 20), seven float32, the ranges' count and
  // five floats, the intensities' count: 4 + 20 + 28 + 4 + 20 + 4 bytes.
  EXPECT_EQ(scan_cdr.size(), 80u);
  const ros2::LaserScan sb = ros2::decode_laser_scan(scan_cdr);
  EXPECT_EQ(sb.header.frame_id, "laser");
  EXPECT_EQ(sb.angle_increment, 0.75f);
  EXPECT_EQ(sb.ranges, scan.ranges);
  EXPECT_THROW(ros2::decode_laser_scan(scan_cdr.substr(0, 60)), std::runtime_error);

  EXPECT_THROW(ros2::decode_markers(markers.substr(0, markers.size() - 3)), std::runtime_error);
  // A count far past the message's end is refused before anything is allocated for it.
  std::string huge = markers;
  huge[4] = '\xff', huge[5] = '\xff', huge[6] = '\xff', huge[7] = '\x7f';
  EXPECT_THROW(ros2::decode_markers(huge), std::runtime_error);
  std::string big_endian = markers;
  big_endian[1] = 0;
  EXPECT_THROW(ros2::decode_markers(big_endian), std::runtime_error);
}

TEST(Ros2SchemasTest, ADefinitionCarriesEachDependencyOnceAsRosbag2WritesIt) {
  const std::string odom = ros2msg_definition("nav_msgs/msg/Odometry");
  EXPECT_EQ(odom.rfind("std_msgs/Header header\nstring child_frame_id\n", 0), 0u);
  const std::string rule = "\n" + std::string(80, '=') + "\n";
  for (const char* dep :
       {"std_msgs/Header", "builtin_interfaces/Time", "geometry_msgs/PoseWithCovariance",
        "geometry_msgs/Pose", "geometry_msgs/Point", "geometry_msgs/Quaternion",
        "geometry_msgs/TwistWithCovariance", "geometry_msgs/Twist", "geometry_msgs/Vector3"}) {
    const std::string line = rule + "MSG: " + dep + "\n";
    const auto at = odom.find(line);
    EXPECT_NE(at, std::string::npos) << dep;
    EXPECT_EQ(odom.find(line, at + 1), std::string::npos) << dep << " once";
  }
  // The Marker's own types come in too (a reader resolves "UVCoordinate" in its package).
  const std::string markers = ros2msg_definition("visualization_msgs/msg/MarkerArray");
  EXPECT_NE(markers.find("MSG: visualization_msgs/UVCoordinate\n"), std::string::npos);
  EXPECT_NE(markers.find("MSG: sensor_msgs/CompressedImage\n"), std::string::npos);
  EXPECT_THROW(ros2msg_definition("conav_msgs/msg/Nothing"), std::invalid_argument);
}

/// A short session as the recorder hands it over: the map, the tree and path, then robot
/// states and pilot exchanges driving from x = 0 to the goal at x = 2.
std::string record_session(const std::string& name, const RecordingOptions& options,
                           bool with_grid) {
  const auto writer = open_recording(temp_file(name), options,
                                     {{"session_id", "s1"},
                                      {"goal", "2.0 0.0 0.0"},
                                      {"goal_tolerance_m", "0.05"},
                                      {"unknown_free", "false"}});
  std::uint64_t t = 1'700'000'000'000'000'000;
  v1::Map map;
  map.set_x_min_m(-1), map.set_y_min_m(-1), map.set_x_max_m(3), map.set_y_max_m(1);
  v1::Circle* c = map.add_obstacles();
  c->set_x_m(1.0), c->set_y_m(0.8), c->set_radius_m(0.1);
  if (with_grid) {
    v1::OccupancyGrid* g = map.mutable_grid();
    g->set_width(4), g->set_height(2), g->set_resolution_m(1.0);
    g->mutable_origin()->set_x_m(-1), g->mutable_origin()->set_y_m(-1);
    g->set_cells(std::string("\x00\x00\x00\x64\x00\x00\x00\x00", 8));
  }
  writer->write(Topic::kMap, t, map.SerializeAsString());
  v1::TreeResponse tree;
  v1::TreeNode* n = tree.add_nodes();
  for (double x : {0.0, 1.0, 2.0}) n->add_edge()->set_x_m(x);
  writer->write(Topic::kTree, t, tree.SerializeAsString());
  v1::TreeResponse path;
  for (double x : {0.0, 2.0}) path.add_path()->set_x_m(x);
  writer->write(Topic::kPath, t, path.SerializeAsString());
  writer->write(Topic::kSnapshot, t, v1::SessionSnapshot().SerializeAsString());
  for (int i = 0; i <= 20; ++i) {
    t += 50'000'000;
    v1::RobotState s;
    s.mutable_pose()->set_x_m(0.1 * i);
    s.set_speed_mps(2.0);
    writer->write(Topic::kRobotState, t, s.SerializeAsString());
    v1::DriveCommand d;
    d.set_speed_mps(2.0);
    d.set_yaw_rate_radps(0.1);
    writer->write(Topic::kDrive, t, d.SerializeAsString());
    v1::PilotCommand p;
    p.set_speed_mps(2.0);
    writer->write(Topic::kPilotCommand, t, p.SerializeAsString());
    v1::GuidanceReply g;
    g.mutable_force_n()->set_x(1.0 * i);
    writer->write(Topic::kGuidance, t, g.SerializeAsString());
    if (with_grid && i % 10 == 0) {  // A laser too: three scans, at 0, 1 and 2 m.
      v1::LaserScan scan;
      scan.set_stamp_s(1.7e9 + i);
      scan.mutable_laser_pose()->set_x_m(0.1 * i + 0.2);
      scan.mutable_laser_pose()->set_theta_rad(0.5);
      scan.set_angle_min_rad(-1.0);
      scan.set_angle_increment_rad(0.5);
      scan.set_range_min_m(0.1);
      scan.set_range_max_m(8.0);
      for (float r : {1.0f, 2.0f, 9.0f, 0.5f, 3.0f}) scan.add_ranges_m(r + 0.1f * i);
      writer->write(Topic::kScan, t, scan.SerializeAsString());
      foxglove::CompressedImage image;  // And a camera frame with each.
      image.mutable_timestamp()->set_seconds(1'700'000'000 + i);
      image.set_format("jpeg");
      image.set_data(std::string("\xff\xd8 frame ") + std::to_string(i));
      writer->write(Topic::kCamera, t, image.SerializeAsString());
    }
  }
  writer->close();
  return temp_file(name);
}

TEST(Ros2ProfileWriterTest, ItWritesRosbag2sProfileChannelsAndRecord) {
  RecordingOptions o;
  o.profile = Profile::kRos2;
  o.cmd_vel_stamped = true;
  const McapFile f = read_mcap(record_session("stamped.mcap", o, true));
  EXPECT_EQ(f.profile, "ros2");
  ASSERT_TRUE(f.complete);
  std::map<std::string, std::string> types;
  for (const auto& [id, ch] : f.channels) {
    EXPECT_EQ(ch.message_encoding, "cdr") << ch.topic;
    EXPECT_EQ(f.schemas.at(ch.schema_id).encoding, "ros2msg") << ch.topic;
    EXPECT_NE(ch.metadata.at("offered_qos_profiles").find("history: keep_last"), std::string::npos);
    types[ch.topic] = f.schemas.at(ch.schema_id).name;
  }
  EXPECT_EQ(types["/cmd_vel"], "geometry_msgs/msg/TwistStamped");
  EXPECT_EQ(types["/odom"], "nav_msgs/msg/Odometry");
  EXPECT_EQ(types["/map"], "nav_msgs/msg/OccupancyGrid");
  EXPECT_EQ(types["/conav/tree"], "visualization_msgs/msg/MarkerArray");
  EXPECT_EQ(types["/scan"], "sensor_msgs/msg/LaserScan");
  EXPECT_EQ(types["/camera/image_raw/compressed"], "sensor_msgs/msg/CompressedImage");
  EXPECT_EQ(types.size(), 11u) << "no channel for the snapshots";
  ASSERT_TRUE(f.metadata.contains("rosbag2"));
  EXPECT_EQ(f.metadata.at("rosbag2").at("ROS_DISTRO"), "jazzy");
  const std::string& yaml = f.metadata.at("rosbag2").at("serialized_metadata");
  EXPECT_NE(yaml.find("message_count: " + std::to_string(f.messages.size())), std::string::npos)
      << yaml;
  EXPECT_NE(yaml.find("name: /odom\n      type: nav_msgs/msg/Odometry"), std::string::npos);
  EXPECT_EQ(f.metadata.at("conav.session").at("session_id"), "s1");

  const McapFile plain =
      read_mcap(record_session("plain.mcap", {.profile = Profile::kRos2}, false));
  std::set<std::string> topics;
  for (const auto& [id, ch] : plain.channels) {
    topics.insert(ch.topic);
    if (ch.topic == "/cmd_vel") {
      EXPECT_EQ(plain.schemas.at(ch.schema_id).name, "geometry_msgs/msg/Twist");
    }
  }
  EXPECT_FALSE(topics.contains("/map")) << "no grid, no /map";
  EXPECT_FALSE(topics.contains("/scan")) << "no scans, no /scan";
}

TEST(Ros2ProfileWriterTest, ARos2RecordingReadsBackAsConavsMessagesAndReplays) {
  const McapFile f = read_mcap(record_session("back.mcap", {.profile = Profile::kRos2}, true));
  const McapFile conav = conav_messages_of_ros2(f);
  std::vector<v1::RobotState> states;
  std::vector<v1::GuidanceReply> replies;
  std::vector<v1::LaserScan> scans;
  std::vector<foxglove::CompressedImage> images;
  v1::Map map;
  for (const McapFile::Message& m : conav.messages) {
    const std::string& topic = conav.channels.at(m.channel_id).topic;
    if (topic == kRobotStateTopic) states.emplace_back().ParseFromString(m.data);
    if (topic == kGuidanceTopic) replies.emplace_back().ParseFromString(m.data);
    if (topic == kMapTopic) map.ParseFromString(m.data);
    if (topic == kScanTopic) scans.emplace_back().ParseFromString(m.data);
    if (topic == kCameraTopic) images.emplace_back().ParseFromString(m.data);
  }
  ASSERT_EQ(images.size(), 3u);
  EXPECT_EQ(images[1].format(), "jpeg");
  EXPECT_EQ(images[1].data(), "\xff\xd8 frame 10");
  EXPECT_EQ(images[1].frame_id(), "camera");
  // Each scan where the laser was (map -> laser on /tf), its beams as they were.
  ASSERT_EQ(scans.size(), 3u);
  EXPECT_NEAR(scans[1].laser_pose().x_m(), 1.2, 1e-12);
  EXPECT_NEAR(scans[1].laser_pose().theta_rad(), 0.5, 1e-12);
  EXPECT_EQ(scans[1].angle_min_rad(), -1.0);
  EXPECT_EQ(scans[1].angle_increment_rad(), 0.5);
  EXPECT_EQ(scans[1].range_max_m(), 8.0);
  ASSERT_EQ(scans[1].ranges_m_size(), 5);
  EXPECT_EQ(scans[1].ranges_m(2), 10.0f) << "beyond range_max: no return, kept as it was";
  ASSERT_EQ(states.size(), 21u);
  EXPECT_NEAR(states[7].pose().x_m(), 0.7, 1e-12);
  EXPECT_EQ(states[7].speed_mps(), 2.0);
  ASSERT_EQ(replies.size(), 21u);
  EXPECT_EQ(replies[3].force_n().x(), 3.0);
  EXPECT_FALSE(replies[19].at_goal());  // x = 1.9: 0.1 m off.
  EXPECT_TRUE(replies[20].at_goal());   // x = 2.0
  EXPECT_EQ(map.x_max_m(), 3.0);
  ASSERT_EQ(map.obstacles_size(), 1);
  EXPECT_NEAR(map.obstacles(0).radius_m(), 0.1, 1e-12);
  EXPECT_EQ(map.grid().width(), 4u);
  EXPECT_EQ(map.grid().cells(), std::string("\x00\x00\x00\x64\x00\x00\x00\x00", 8));

  const Replay r = replay(f);
  EXPECT_EQ(r.summary.profile, "ros2");
  ASSERT_TRUE(r.summary.time_to_goal_s.has_value());
  EXPECT_NEAR(*r.summary.time_to_goal_s, 1.0, 1e-6);  // The 20th state after the first.
  EXPECT_EQ(r.summary.messages.at("/odom"), 21u);
  EXPECT_EQ(r.summary.messages.at("/tf"), 24u) << "a state's map -> base_link, a scan's laser";
  EXPECT_EQ(r.summary.messages.at("/scan"), 3u);
  EXPECT_EQ(r.summary.compute_us.n, 0u) << "a ros2 file has no compute times";
  EXPECT_EQ(r.scene.tree_edges.size(), 2u);
  // The grid's occupied cell (x 2..3, y -1..0) and the circle: the nearest edge to the
  // robot's end at (2, 0) is the cell's corner, 0 m away.
  EXPECT_NEAR(r.summary.min_clearance_m, 0.0, 0.75);
}

TEST(Ros2ProfileWriterTest, AMessageThatDoesNotDecodeIsNamedAndAProfileMustBeKnown) {
  const auto writer = open_recording(temp_file("bad.mcap"), {.profile = Profile::kRos2}, {});
  try {
    writer->write(Topic::kRobotState, 1, "\xff\xff\xff");
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/robot/state"), std::string::npos) << e.what();
  }
  EXPECT_EQ(profile_named("ros2"), Profile::kRos2);
  EXPECT_EQ(profile_named("conav"), Profile::kConav);
  try {
    profile_named("bag");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("conav or ros2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace conav::mcap
