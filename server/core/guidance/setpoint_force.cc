#include "server/core/guidance/setpoint_force.h"

#include <cmath>

#include "server/core/guidance/lookahead.h"

namespace conav::guidance {

HapticForce haptic_of(const ForceSetpoint& sp, const Eigen::Vector2d& force_n) {
  if (sp.lookahead_m > 0.0) {
    // At the look-ahead point the force's lateral part is k_f l (omega_target - omega): a
    // spring on the turn-rate axis, like the longitudinal part on the speed axis.
    const Eigen::Vector2d f = in_robot_frame(force_n, sp.heading_rad);
    return {sp.k_v * f.x(), sp.k_omega * f.y()};
  }
  HapticForce h = split_force(force_n, sp.heading_rad, sp.k_v, sp.k_omega);
  if (sp.turn_toward_safe_velocity) {
    // Turn toward the safe velocity, and not at all once heading along it.
    const Eigen::Vector2d u = in_robot_frame(sp.u_target_mps, sp.heading_rad);
    h.angular_n = u.x() == 0.0 && u.y() == 0.0 ? 0.0 : sp.k_omega * std::atan2(u.y(), u.x());
  }
  return h;
}

SetpointForce force_at(const ForceSetpoint& sp, const Eigen::Vector2d& u_ref) {
  SetpointForce out;
  if (sp.no_force) return out;
  out.raw_force_n = sp.k_f * (sp.u_target_mps - u_ref);
  out.zero_command = u_ref.norm() <= sp.zero_command_mps;
  if (!out.zero_command) {
    out.force_n = out.raw_force_n;
    out.haptic = haptic_of(sp, out.force_n);
  }
  return out;
}

geometry::Pose2 predict_pose(const geometry::Pose2& p, double v, double w, double t) {
  if (std::abs(w * t) < 1e-9) {
    return {p.x + v * t * std::cos(p.theta), p.y + v * t * std::sin(p.theta), p.theta};
  }
  const double theta = p.theta + w * t;
  return {p.x + v / w * (std::sin(theta) - std::sin(p.theta)),
          p.y - v / w * (std::cos(theta) - std::cos(p.theta)), std::remainder(theta, 2 * M_PI)};
}

Eigen::Vector2d unicycle_u_ref(double speed_mps, double heading_rad) {
  return speed_mps * Eigen::Vector2d(std::cos(heading_rad), std::sin(heading_rad));
}

Eigen::Vector2d command_velocity(const ForceSetpoint& sp, double v, double w) {
  if (sp.lookahead_m > 0.0) return lookahead_velocity(v, w, sp.heading_rad, sp.lookahead_m);
  return unicycle_u_ref(v, sp.heading_rad);
}

}  // namespace conav::guidance
