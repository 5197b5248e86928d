#include "devices/dds/ros2_conversions.h"

#include <chrono>
#include <cmath>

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

}  // namespace conav::devices::dds
