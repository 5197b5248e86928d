#include "proto/convert/scan_wire.h"

#include <cmath>
#include <numbers>
#include <string>

#include "proto/convert/geometry_wire.h"
#include "proto/convert/wire_error.h"
#include "proto/convert/wire_limits.h"

namespace conav::convert {
namespace {

void require(bool ok, const std::string& what, double value) {
  if (!ok) throw WireError("scan." + what + " (" + std::to_string(value) + ")");
}

}  // namespace

v1::LaserScan to_proto(const sensing::LaserScan& scan, const geometry::Pose2& laser_in_map,
                       double stamp_s) {
  v1::LaserScan out;
  out.set_stamp_s(stamp_s);
  *out.mutable_laser_pose() = to_proto(laser_in_map);
  out.set_angle_min_rad(scan.angle_min_rad);
  out.set_angle_increment_rad(scan.angle_increment_rad);
  out.set_range_min_m(scan.range_min_m);
  out.set_range_max_m(scan.range_max_m);
  out.mutable_ranges_m()->Assign(scan.ranges_m.begin(), scan.ranges_m.end());
  return out;
}

void check(const v1::LaserScan& s) {
  constexpr double kTurn = 2.0 * std::numbers::pi;
  require(std::isfinite(s.stamp_s()) && s.stamp_s() > 0.0, "stamp_s must be finite and > 0",
          s.stamp_s());
  const geometry::Pose2 laser = checked_pose(s.laser_pose(), "scan.laser_pose");
  for (double v : {laser.x, laser.y}) {
    require(std::abs(v) <= kMaxCoordinateM, "laser_pose is beyond 1e6 m", v);
  }
  const auto n = static_cast<std::size_t>(s.ranges_m_size());
  if (n == 0 || n > kMaxScanRanges) {
    throw WireError("scan.ranges_m must hold 1 to " + std::to_string(kMaxScanRanges) +
                    " beams, got " + std::to_string(n));
  }
  require(std::isfinite(s.angle_min_rad()) && std::abs(s.angle_min_rad()) <= kTurn,
          "angle_min_rad must be finite and within 2 pi", s.angle_min_rad());
  const double inc = s.angle_increment_rad();
  require(std::isfinite(inc) && inc != 0.0 && static_cast<double>(n - 1) * std::abs(inc) <= kTurn,
          "angle_increment_rad must be finite, non-zero and span at most 2 pi", inc);
  require(std::isfinite(s.range_min_m()) && s.range_min_m() >= 0.0,
          "range_min_m must be finite and >= 0", s.range_min_m());
  require(std::isfinite(s.range_max_m()) && s.range_max_m() > s.range_min_m() &&
              s.range_max_m() <= kMaxScanRangeM,
          "range_max_m must be finite, > range_min_m and <= 1000 m", s.range_max_m());
}

}  // namespace conav::convert
