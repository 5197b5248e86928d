#include "server/mcap/ros2_messages.h"

#include <cmath>

#include "server/mcap/cdr.h"

namespace conav::mcap::ros2 {
namespace {

using cdr::Reader, cdr::Writer;

void put(Writer& w, const Header& h) {
  w.put(static_cast<std::int32_t>(h.stamp_ns / 1'000'000'000));  // builtin_interfaces/Time
  w.put(static_cast<std::uint32_t>(h.stamp_ns % 1'000'000'000));
  w.str(h.frame_id);
}
Header get_header(Reader& r) {
  Header h;
  const auto sec = r.get<std::int32_t>();
  const auto nanosec = r.get<std::uint32_t>();
  h.stamp_ns = static_cast<std::uint64_t>(std::max<std::int64_t>(0, sec)) * 1'000'000'000 + nanosec;
  h.frame_id = r.str();
  return h;
}
void put3(Writer& w, double x, double y, double z) {
  w.put(x);
  w.put(y);
  w.put(z);
}
void put_quaternion(Writer& w, double yaw) {
  put3(w, 0.0, 0.0, std::sin(yaw / 2));
  w.put(std::cos(yaw / 2));
}
double get_yaw(Reader& r) {
  const auto x = r.get<double>(), y = r.get<double>(), z = r.get<double>(), q = r.get<double>();
  return std::atan2(2 * (q * z + x * y), 1 - 2 * (y * y + z * z));
}
void put(Writer& w, const Pose& p) {  // Point position, Quaternion orientation.
  put3(w, p.x, p.y, p.z);
  put_quaternion(w, p.yaw);
}
Pose get_pose(Reader& r) {
  Pose p;
  p.x = r.get<double>();
  p.y = r.get<double>();
  p.z = r.get<double>();
  p.yaw = get_yaw(r);
  return p;
}
void put(Writer& w, const Twist& t) {
  put3(w, t.linear_x, t.linear_y, 0.0);
  put3(w, 0.0, 0.0, t.angular_z);
}
Twist get_twist(Reader& r) {
  Twist t;
  t.linear_x = r.get<double>();
  t.linear_y = r.get<double>();
  (void)r.get<double>();
  (void)r.get<double>();
  (void)r.get<double>();
  t.angular_z = r.get<double>();
  return t;
}
void put_zeros(Writer& w, int n) {
  for (int i = 0; i < n; ++i) w.put(0.0);
}
void skip_doubles(Reader& r, int n) {
  for (int i = 0; i < n; ++i) (void)r.get<double>();
}
void put(Writer& w, const Color& c) {
  w.put(c.r);
  w.put(c.g);
  w.put(c.b);
  w.put(c.a);
}
Color get_color(Reader& r) {
  Color c;
  c.r = r.get<float>();
  c.g = r.get<float>();
  c.b = r.get<float>();
  c.a = r.get<float>();
  return c;
}

}  // namespace

std::string encode(const Odometry& m) {
  Writer w;
  put(w, m.header);
  w.str(m.child_frame_id);
  put(w, m.pose);
  put_zeros(w, 36);  // Covariance: unknown.
  put(w, Twist{m.linear_x, m.linear_y, m.angular_z});
  put_zeros(w, 36);
  return w.bytes();
}
Odometry decode_odometry(std::string_view cdr) {
  Reader r(cdr);
  Odometry m;
  m.header = get_header(r);
  m.child_frame_id = r.str();
  m.pose = get_pose(r);
  skip_doubles(r, 36);
  const Twist t = get_twist(r);
  m.linear_x = t.linear_x;
  m.linear_y = t.linear_y;
  m.angular_z = t.angular_z;
  skip_doubles(r, 36);
  return m;
}

std::string encode(const Twist& m) {
  Writer w;
  put(w, m);
  return w.bytes();
}
Twist decode_twist(std::string_view cdr) {
  Reader r(cdr);
  return get_twist(r);
}

std::string encode(const TwistStamped& m) {
  Writer w;
  put(w, m.header);
  put(w, m.twist);
  return w.bytes();
}
TwistStamped decode_twist_stamped(std::string_view cdr) {
  Reader r(cdr);
  TwistStamped m;
  m.header = get_header(r);
  m.twist = get_twist(r);
  return m;
}

std::string encode(const WrenchStamped& m) {
  Writer w;
  put(w, m.header);
  put3(w, m.force_x, m.force_y, 0.0);
  put3(w, 0.0, 0.0, 0.0);
  return w.bytes();
}
WrenchStamped decode_wrench_stamped(std::string_view cdr) {
  Reader r(cdr);
  WrenchStamped m;
  m.header = get_header(r);
  m.force_x = r.get<double>();
  m.force_y = r.get<double>();
  skip_doubles(r, 4);
  return m;
}

std::string encode_tf(const std::vector<Transform>& transforms) {
  Writer w;
  w.count(transforms.size());
  for (const Transform& t : transforms) {
    put(w, t.header);
    w.str(t.child_frame_id);
    put(w, t.pose);  // Vector3 translation, Quaternion rotation: the same layout as a Pose.
  }
  return w.bytes();
}
std::vector<Transform> decode_tf(std::string_view cdr) {
  Reader r(cdr);
  std::vector<Transform> out(r.count(4 + 4 + 4 + 4 + 56));
  for (Transform& t : out) {
    t.header = get_header(r);
    t.child_frame_id = r.str();
    t.pose = get_pose(r);
  }
  return out;
}

std::string encode(const Path& m) {
  Writer w;
  put(w, m.header);
  w.count(m.poses.size());
  for (const Pose& p : m.poses) {
    put(w, m.header);  // geometry_msgs/PoseStamped
    put(w, p);
  }
  return w.bytes();
}
Path decode_path(std::string_view cdr) {
  Reader r(cdr);
  Path m;
  m.header = get_header(r);
  m.poses.resize(r.count(4 + 4 + 4 + 56));
  for (Pose& p : m.poses) {
    (void)get_header(r);
    p = get_pose(r);
  }
  return m;
}

std::string encode_markers(const std::vector<Marker>& markers) {
  Writer w;
  w.count(markers.size());
  for (const Marker& m : markers) {
    put(w, m.header);
    w.str(m.ns);
    w.put(m.id);
    w.put(m.type);
    w.put(m.action);
    put(w, m.pose);
    put3(w, m.scale.x, m.scale.y, m.scale.z);
    put(w, m.color);
    w.put(std::int32_t{0});  // lifetime: forever
    w.put(std::uint32_t{0});
    w.put(std::uint8_t{0});  // frame_locked
    w.count(m.points.size());
    for (const Point& p : m.points) put3(w, p.x, p.y, p.z);
    w.count(0);        // colors
    w.str("");         // texture_resource
    put(w, Header{});  // texture: sensor_msgs/CompressedImage
    w.str("");
    w.octets("");
    w.count(0);  // uv_coordinates
    w.str("");   // text
    w.str("");   // mesh_resource
    w.str("");   // mesh_file: filename, data
    w.octets("");
    w.put(std::uint8_t{0});  // mesh_use_embedded_materials
  }
  return w.bytes();
}
std::vector<Marker> decode_markers(std::string_view cdr) {
  Reader r(cdr);
  std::vector<Marker> out(r.count(100));
  for (Marker& m : out) {
    m.header = get_header(r);
    m.ns = r.str();
    m.id = r.get<std::int32_t>();
    m.type = r.get<std::int32_t>();
    m.action = r.get<std::int32_t>();
    m.pose = get_pose(r);
    m.scale.x = r.get<double>();
    m.scale.y = r.get<double>();
    m.scale.z = r.get<double>();
    m.color = get_color(r);
    (void)r.get<std::int32_t>();
    (void)r.get<std::uint32_t>();
    (void)r.get<std::uint8_t>();
    m.points.resize(r.count(24));
    for (Point& p : m.points) {
      p.x = r.get<double>();
      p.y = r.get<double>();
      p.z = r.get<double>();
    }
    for (std::size_t i = r.count(16); i > 0; --i) (void)get_color(r);
    (void)r.str();
    (void)get_header(r);
    (void)r.str();
    (void)r.octets();
    for (std::size_t i = r.count(8); i > 0; --i) {
      (void)r.get<float>();
      (void)r.get<float>();
    }
    (void)r.str();
    (void)r.str();
    (void)r.str();
    (void)r.octets();
    (void)r.get<std::uint8_t>();
  }
  return out;
}

std::string encode(const OccupancyGrid& m) {
  Writer w;
  put(w, m.header);
  w.put(static_cast<std::int32_t>(m.header.stamp_ns / 1'000'000'000));  // map_load_time
  w.put(static_cast<std::uint32_t>(m.header.stamp_ns % 1'000'000'000));
  w.put(m.resolution);
  w.put(m.width);
  w.put(m.height);
  put(w, m.origin);
  w.octets(m.data);
  return w.bytes();
}
OccupancyGrid decode_occupancy_grid(std::string_view cdr) {
  Reader r(cdr);
  OccupancyGrid m;
  m.header = get_header(r);
  (void)r.get<std::int32_t>();
  (void)r.get<std::uint32_t>();
  m.resolution = r.get<float>();
  m.width = r.get<std::uint32_t>();
  m.height = r.get<std::uint32_t>();
  m.origin = get_pose(r);
  m.data = std::string(r.octets());
  return m;
}

std::string encode(const LaserScan& m) {
  Writer w;
  put(w, m.header);
  for (float v :
       {m.angle_min, m.angle_max, m.angle_increment, 0.0f, 0.0f, m.range_min, m.range_max}) {
    w.put(v);  // time_increment and scan_time: 0, unknown.
  }
  w.count(m.ranges.size());
  for (float r : m.ranges) w.put(r);
  w.count(0);  // intensities
  return w.bytes();
}
LaserScan decode_laser_scan(std::string_view cdr) {
  Reader r(cdr);
  LaserScan m;
  m.header = get_header(r);
  m.angle_min = r.get<float>();
  m.angle_max = r.get<float>();
  m.angle_increment = r.get<float>();
  (void)r.get<float>();
  (void)r.get<float>();
  m.range_min = r.get<float>();
  m.range_max = r.get<float>();
  m.ranges.resize(r.count(4));
  for (float& v : m.ranges) v = r.get<float>();
  return m;
}

std::string encode(const CompressedImage& m) {
  Writer w;
  put(w, m.header);
  w.str(m.format);
  w.octets(m.data);
  return w.bytes();
}
CompressedImage decode_compressed_image(std::string_view cdr) {
  Reader r(cdr);
  CompressedImage m;
  m.header = get_header(r);
  m.format = r.str();
  m.data = std::string(r.octets());
  return m;
}

}  // namespace conav::mcap::ros2
