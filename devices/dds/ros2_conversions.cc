#include "devices/dds/ros2_conversions.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace conav::devices::dds {

double yaw_of(const geometry_msgs_msg_dds__Quaternion_& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

geometry_msgs_msg_dds__Quaternion_ quaternion_of(double yaw_rad) {
  return {0.0, 0.0, std::sin(0.5 * yaw_rad), std::cos(0.5 * yaw_rad)};
}

std::optional<Odometry> from_ros(const nav_msgs_msg_dds__Odometry_& m, DeviceTime received) {
  const auto& p = m.pose.pose.position;
  const auto& q = m.pose.pose.orientation;
  const auto& t = m.twist.twist;
  for (double v : {p.x, p.y, q.x, q.y, q.z, q.w, t.linear.x, t.angular.z}) {
    if (!std::isfinite(v)) return std::nullopt;
  }
  if (q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w < 1e-6) return std::nullopt;
  Odometry o;
  o.pose = {p.x, p.y, yaw_of(q)};
  o.speed_mps = t.linear.x;
  o.yaw_rate_radps = t.angular.z;
  o.stamp = received;
  return o;
}

std::optional<sensing::LaserScan> from_ros(const sensor_msgs_msg_dds__LaserScan_& m) {
  for (float v : {m.angle_min, m.angle_increment, m.range_min, m.range_max}) {
    if (!std::isfinite(v)) return std::nullopt;
  }
  if (m.angle_increment == 0.0F || m.range_min < 0.0F || m.range_min >= m.range_max) {
    return std::nullopt;
  }
  if (m.ranges._length == 0 || m.ranges._length > kMaxScanBeams || m.ranges._buffer == nullptr) {
    return std::nullopt;
  }
  sensing::LaserScan s;
  s.angle_min_rad = m.angle_min;
  s.angle_increment_rad = m.angle_increment;
  s.range_min_m = m.range_min;
  s.range_max_m = m.range_max;
  s.ranges_m.assign(m.ranges._buffer, m.ranges._buffer + m.ranges._length);
  return s;
}

sensor_msgs_msg_dds__LaserScan_ to_ros(const sensing::LaserScan& scan, double scan_period_s) {
  sensor_msgs_msg_dds__LaserScan_ m{};
  m.header.stamp = ros_now();
  m.header.frame_id = const_cast<char*>("laser");
  const auto n = static_cast<std::uint32_t>(scan.ranges_m.size());
  m.angle_min = static_cast<float>(scan.angle_min_rad);
  m.angle_increment = static_cast<float>(scan.angle_increment_rad);
  m.angle_max = static_cast<float>(scan.angle_min_rad + (n - 1.0) * scan.angle_increment_rad);
  m.scan_time = static_cast<float>(scan_period_s);
  m.range_min = static_cast<float>(scan.range_min_m);
  m.range_max = static_cast<float>(scan.range_max_m);
  m.ranges._length = m.ranges._maximum = n;
  m.ranges._buffer = const_cast<float*>(scan.ranges_m.data());
  m.ranges._release = false;  // Borrowed: Cyclone must not free it.
  return m;
}

geometry_msgs_msg_dds__Twist_ twist_of(double speed_mps, double yaw_rate_radps) {
  geometry_msgs_msg_dds__Twist_ t{};
  t.linear.x = speed_mps;
  t.angular.z = yaw_rate_radps;
  return t;
}

geometry_msgs_msg_dds__TwistStamped_ twist_stamped_of(double speed_mps, double yaw_rate_radps,
                                                      const std::string& frame_id) {
  geometry_msgs_msg_dds__TwistStamped_ t{};
  t.header.stamp = ros_now();
  t.header.frame_id = const_cast<char*>(frame_id.c_str());  // Cyclone only reads it.
  t.twist = twist_of(speed_mps, yaw_rate_radps);
  return t;
}

double stamp_age_s(const builtin_interfaces_msg_dds__Time_& stamp) {
  const double now_s =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  return now_s - (static_cast<double>(stamp.sec) + 1e-9 * static_cast<double>(stamp.nanosec));
}

builtin_interfaces_msg_dds__Time_ ros_now() {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::system_clock::now().time_since_epoch())
                      .count();
  builtin_interfaces_msg_dds__Time_ t{};
  t.sec = static_cast<std::int32_t>(ns / 1'000'000'000);
  t.nanosec = static_cast<std::uint32_t>(ns % 1'000'000'000);
  return t;
}

geometry::OccupancyGrid grid_of(const nav_msgs_msg_dds__OccupancyGrid_& m) {
  const auto fail = [](const std::string& what) { throw std::invalid_argument("/map: " + what); };
  geometry::OccupancyGrid g;
  g.width = m.info.width;
  g.height = m.info.height;
  std::uint64_t n = 0;
  try {
    n = geometry::checked_grid_cells(g.width, g.height);
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
  if (m.data._length != n) {
    fail("data has " + std::to_string(m.data._length) + " cells, but " + std::to_string(g.width) +
         " x " + std::to_string(g.height) + " needs " + std::to_string(n));
  }
  // float32 on the wire: 0.05 arrives as 0.0500000007; the value the map was made with is
  // the shortest decimal that rounds to it.
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", static_cast<double>(m.info.resolution));
  g.resolution_m = std::strtod(text, nullptr);
  const auto& p = m.info.origin.position;
  const auto& q = m.info.origin.orientation;
  const double norm2 = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
  if (!(norm2 > 0.25 && norm2 < 2.25)) fail("info.origin.orientation is not a rotation");
  g.origin = {p.x, p.y, yaw_of(q)};
  g.cells.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::int8_t v = m.data._buffer[i];
    if (v < -1 || v > 100) {
      fail("cell (" + std::to_string(i % g.width) + ", " + std::to_string(i / g.width) +
           ") holds " + std::to_string(v) + "; cells are -1 (unknown) or 0-100");
    }
    g.cells[i] = static_cast<std::uint8_t>(v);  // -1 is 255: unknown.
  }
  try {
    geometry::validate_grid(g);
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
  return g;
}

nav_msgs_msg_dds__OccupancyGrid_ to_ros(const geometry::OccupancyGrid& g,
                                        const std::string& frame_id) {
  nav_msgs_msg_dds__OccupancyGrid_ m{};
  m.header.stamp = ros_now();
  m.header.frame_id = const_cast<char*>(frame_id.c_str());  // Cyclone only reads it.
  m.info.map_load_time = m.header.stamp;
  m.info.resolution = static_cast<float>(g.resolution_m);
  m.info.width = g.width;
  m.info.height = g.height;
  m.info.origin.position.x = g.origin.x;
  m.info.origin.position.y = g.origin.y;
  m.info.origin.orientation = quaternion_of(g.origin.theta);
  // 255 (unknown) is -1 as int8: the bytes are nav_msgs' as they are.
  m.data._buffer = const_cast<std::int8_t*>(reinterpret_cast<const std::int8_t*>(g.cells.data()));
  m.data._length = m.data._maximum = static_cast<std::uint32_t>(g.cells.size());
  m.data._release = false;  // Borrowed.
  return m;
}

}  // namespace conav::devices::dds
