#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace conav::mcap::ros2 {

// The ROS 2 messages a ros2-profile recording holds, as far as a planar robot fills them,
// with their CDR form (cdr.h) both ways. Fields conav never sets (z, roll, pitch,
// covariances, a marker's texture, mesh and text) are written as zeros and empty, and read
// past. Times are nanoseconds since the Unix epoch; angles a yaw about +z (radians).

struct Header {
  std::uint64_t stamp_ns = 0;
  std::string frame_id;
};
struct Pose {
  double x = 0, y = 0, z = 0, yaw = 0;
};
struct Point {
  double x = 0, y = 0, z = 0;
};
struct Color {
  float r = 0, g = 0, b = 0, a = 1;
};

/// nav_msgs/msg/Odometry: the pose in header.frame_id, the twist in child_frame_id.
struct Odometry {
  Header header;
  std::string child_frame_id;
  Pose pose;
  double linear_x = 0, linear_y = 0, angular_z = 0;
};
/// geometry_msgs/msg/Twist, planar.
struct Twist {
  double linear_x = 0, linear_y = 0, angular_z = 0;
};
/// geometry_msgs/msg/TwistStamped.
struct TwistStamped {
  Header header;
  Twist twist;
};
/// geometry_msgs/msg/WrenchStamped: a planar force, no torque.
struct WrenchStamped {
  Header header;
  double force_x = 0, force_y = 0;
};
/// geometry_msgs/msg/TransformStamped (in tf2_msgs/msg/TFMessage).
struct Transform {
  Header header;
  std::string child_frame_id;
  Pose pose;  ///< Translation and rotation.
};
/// nav_msgs/msg/Path: each pose stamped as the path.
struct Path {
  Header header;
  std::vector<Pose> poses;
};
/// visualization_msgs/msg/Marker.
struct Marker {
  enum Type : std::int32_t { kCylinder = 3, kLineStrip = 4, kLineList = 5 };
  enum Action : std::int32_t { kAdd = 0, kDeleteAll = 3 };
  Header header;
  std::string ns;
  std::int32_t id = 0, type = kCylinder, action = kAdd;
  Pose pose;
  Point scale;
  Color color;
  std::vector<Point> points;
};
/// nav_msgs/msg/OccupancyGrid: `data` row-major int8 occupancy (-1 unknown, 0..100).
struct OccupancyGrid {
  Header header;
  float resolution = 0;
  std::uint32_t width = 0, height = 0;
  Pose origin;
  std::string data;
};
/// sensor_msgs/msg/LaserScan: beams from angle_min by angle_increment about the laser
/// frame's z; no intensities, no timing within the scan (conav's scans carry neither).
struct LaserScan {
  Header header;
  float angle_min = 0, angle_max = 0, angle_increment = 0;
  float range_min = 0, range_max = 0;
  std::vector<float> ranges;
};

/// sensor_msgs/msg/CompressedImage: `data` in `format` ("jpeg").
struct CompressedImage {
  Header header;
  std::string format;
  std::string data;
};

std::string encode(const Odometry& m);
std::string encode(const Twist& m);
std::string encode(const TwistStamped& m);
std::string encode(const WrenchStamped& m);
std::string encode_tf(const std::vector<Transform>& transforms);  ///< A TFMessage.
std::string encode(const Path& m);
std::string encode_markers(const std::vector<Marker>& markers);  ///< A MarkerArray.
std::string encode(const OccupancyGrid& m);
std::string encode(const LaserScan& m);
std::string encode(const CompressedImage& m);

/// @throws std::runtime_error when `cdr` is not one (too short, a count past its end).
Odometry decode_odometry(std::string_view cdr);
Twist decode_twist(std::string_view cdr);
TwistStamped decode_twist_stamped(std::string_view cdr);
WrenchStamped decode_wrench_stamped(std::string_view cdr);
std::vector<Transform> decode_tf(std::string_view cdr);
Path decode_path(std::string_view cdr);
std::vector<Marker> decode_markers(std::string_view cdr);
OccupancyGrid decode_occupancy_grid(std::string_view cdr);
LaserScan decode_laser_scan(std::string_view cdr);
CompressedImage decode_compressed_image(std::string_view cdr);

}  // namespace conav::mcap::ros2
