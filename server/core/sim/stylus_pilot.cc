#include "server/core/sim/stylus_pilot.h"

#include <algorithm>
#include <cmath>

#include "server/core/geometry/angle.h"

namespace conav::sim {

StylusPilot::StylusPilot(PilotKind kind, const guidance::GuidanceParams& guidance,
                         double own_d_safe_m2, const stylus::StylusHand& hand,
                         const stylus::StylusMapping& mapping)
    : kind_(kind),
      k_f_(guidance.k_f),
      detour_(kind, guidance.k_f, guidance.cbf, own_d_safe_m2),
      hand_(hand),
      mapping_(mapping),
      stylus_m_(hand.initial_position()) {}

void StylusPilot::update(const guidance::GuidanceOutput& out, const Eigen::Vector2d& u_ref,
                         const UnicycleState& robot, std::span<const guidance::MovingCircle> known,
                         std::span<const guidance::MovingCircle> seen_only_by_pilot, double dt_s) {
  if (kind_ == PilotKind::kAdversarial) {
    const Eigen::Vector2d x = robot.pose.position();
    const Eigen::Vector2d dir = VirtualPilot::toward_nearest(x, known, seen_only_by_pilot);
    Eigen::Vector3d target = hand_.initial_position();
    if (dir.squaredNorm() > 0.0) {
      // Full speed ahead, turning at the obstacle with a gain of 3 (rad/s per rad of bearing).
      const double bearing = geometry::wrap_angle(std::atan2(dir.y(), dir.x()) - robot.pose.theta);
      const double w =
          std::clamp(3.0 * bearing, -mapping_.max_yaw_rate_radps, mapping_.max_yaw_rate_radps);
      const double y =
          std::copysign(mapping_.deadband_m + std::abs(w) / mapping_.yaw_rate_per_m, w);
      target = Eigen::Vector3d(hand_.workspace_m, y, 0.0);
    }
    hand_.steer_to(stylus_m_, target, 0.1, dt_s);
    return;
  }
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  if (!out.setpoint.no_force) {
    Eigen::Vector2d planar = k_f_ * (out.setpoint.u_target_mps - u_ref);
    planar += detour_.detour_push(out, out.control_point_m, known, seen_only_by_pilot,
                                  std::abs(robot.speed_mps), dt_s);
    const guidance::HapticForce h = guidance::haptic_of(out.setpoint, planar);
    force = mapping_.to_stylus_force(h.linear_n, h.angular_n, out.setpoint.max_force_n);
  }
  hand_.step(stylus_m_, force, dt_s);
}

}  // namespace conav::sim
