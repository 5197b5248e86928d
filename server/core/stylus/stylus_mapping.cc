#include "server/core/stylus/stylus_mapping.h"

#include <algorithm>
#include <cmath>

namespace conav::stylus {
namespace {

double past_deadband(double x, double deadband) {
  if (std::abs(x) <= deadband) return 0.0;
  return x > 0 ? x - deadband : x + deadband;
}

}  // namespace

StylusMapping::Command StylusMapping::to_command(const Eigen::Vector3d& p) const {
  if (!p.allFinite()) return {};
  Command c;
  c.speed_mps =
      std::clamp(speed_per_m * past_deadband(p.x(), deadband_m), -max_speed_mps, max_speed_mps);
  c.yaw_rate_radps = std::clamp(yaw_rate_per_m * past_deadband(p.y(), deadband_m),
                                -max_yaw_rate_radps, max_yaw_rate_radps);
  return c;
}

Eigen::Vector3d StylusMapping::to_stylus_force(double force_linear_n, double force_angular_n,
                                               double max_force_n) const {
  if (!std::isfinite(force_linear_n) || !std::isfinite(force_angular_n) || !(max_force_n >= 0.0)) {
    return Eigen::Vector3d::Zero();
  }
  const double v = std::clamp(force_linear_n, -max_force_n, max_force_n);
  const double w = std::clamp(force_angular_n, -max_force_n, max_force_n);
  Eigen::Vector3d f(force_gain * v, force_gain * w, 0.0);
  const double n = f.norm();
  if (!std::isfinite(n)) return Eigen::Vector3d::Zero();  // A gain that overflows.
  if (n > max_device_force_n) f *= max_device_force_n / n;
  return f;
}

}  // namespace conav::stylus
