#include "server/core/guidance/haptic_split.h"

#include <cmath>
#include <numbers>

namespace conav::guidance {

HapticForce split_force(const Eigen::Vector2d& force_n, double heading_rad, double k_v,
                        double k_omega) {
  const double c = std::cos(heading_rad);
  const double s = std::sin(heading_rad);
  const double longitudinal = c * force_n.x() + s * force_n.y();
  const double lateral = -s * force_n.x() + c * force_n.y();
  HapticForce out;
  out.linear_n = k_v * longitudinal;
  if (longitudinal != 0.0) {
    out.angular_n = k_omega * std::atan(lateral / longitudinal);
  } else if (lateral != 0.0) {
    out.angular_n = k_omega * std::copysign(std::numbers::pi / 2.0, lateral);
  }
  return out;
}

}  // namespace conav::guidance
