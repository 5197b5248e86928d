#include "server/core/sensing/map_returns.h"

#include <cmath>
#include <limits>

namespace conav::sensing {

std::size_t mask_map_returns(LaserScan& scan, const geometry::Pose2& laser,
                             const geometry::DistanceField& field, double tolerance_m) {
  std::size_t masked = 0;
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double r = scan.ranges_m[i];
    if (!std::isfinite(r)) continue;
    const double a =
        laser.theta + scan.angle_min_rad + static_cast<double>(i) * scan.angle_increment_rad;
    const Eigen::Vector2d hit = laser.position() + r * Eigen::Vector2d(std::cos(a), std::sin(a));
    if (field.clearance_m(hit) <= tolerance_m) {
      scan.ranges_m[i] = std::numeric_limits<float>::infinity();
      ++masked;
    }
  }
  return masked;
}

}  // namespace conav::sensing
