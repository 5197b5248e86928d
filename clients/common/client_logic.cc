#include "clients/common/client_logic.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "server/core/geometry/angle.h"

namespace conav::clients {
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

Eigen::Vector3d StylusMapping::to_stylus_force(double force_linear_n,
                                               double force_angular_n) const {
  if (!std::isfinite(force_linear_n) || !std::isfinite(force_angular_n)) {
    return Eigen::Vector3d::Zero();
  }
  const double v = std::clamp(force_linear_n, -guidance_max_force_n, guidance_max_force_n);
  const double w = std::clamp(force_angular_n, -guidance_max_force_n, guidance_max_force_n);
  Eigen::Vector3d f(force_gain * v, force_gain * w, 0.0);
  const double n = f.norm();
  if (!std::isfinite(n)) return Eigen::Vector3d::Zero();  // A gain that overflows.
  if (n > max_device_force_n) f *= max_device_force_n / n;
  return f;
}

double force_scale(std::optional<Clock::time_point> last_reply, Clock::time_point now,
                   std::chrono::milliseconds stale_after, std::chrono::milliseconds ramp) {
  if (!last_reply) return 0.0;
  const auto age = now - *last_reply;
  if (age <= stale_after) return 1.0;
  if (ramp.count() <= 0) return 0.0;
  const double into = std::chrono::duration<double>(age - stale_after).count() /
                      std::chrono::duration<double>(ramp).count();
  return std::clamp(1.0 - into, 0.0, 1.0);
}

void Deadman::on_command(double speed_mps, double yaw_rate_radps, Clock::time_point now) {
  v_ = speed_mps;
  w_ = yaw_rate_radps;
  last_ = now;
}

Deadman::Twist Deadman::current(Clock::time_point now) const {
  if (!last_ || now - *last_ > timeout_) return {};
  return {v_, w_, false};
}

geometry::Pose2 odom_to_map(const geometry::Pose2& origin, const geometry::Pose2& p) {
  const double c = std::cos(origin.theta), s = std::sin(origin.theta);
  return {origin.x + c * p.x - s * p.y, origin.y + s * p.x + c * p.y,
          geometry::wrap_angle(origin.theta + p.theta)};
}

}  // namespace conav::clients
