#pragma once

#include <Eigen/Core>

namespace conav::guidance {

/// The look-ahead point of a unicycle (README, "A CBF for the unicycle"): p = x + l e(theta),
/// e(theta) = [cos theta, sin theta]. Unlike the axle's centre, p is fully actuated:
///   p' = v e(theta) + l omega e'(theta) = R(theta) [v, l omega],
/// so any velocity of p is one (v, omega), and back.
Eigen::Vector2d lookahead_point(const Eigen::Vector2d& position_m, double heading_rad,
                                double lookahead_m);

/// R(theta)^T v: a map-frame vector's parts along and across (to the left of) the heading.
Eigen::Vector2d in_robot_frame(const Eigen::Vector2d& v, double heading_rad);

/// p' = R(theta) [v, l omega] for the command (v, omega).
Eigen::Vector2d lookahead_velocity(double speed_mps, double yaw_rate_radps, double heading_rad,
                                   double lookahead_m);

/// (v, omega) = diag(1, 1/l) R(theta)^T p': the one command that moves p at `velocity_mps`.
struct Twist {
  double speed_mps = 0.0;
  double yaw_rate_radps = 0.0;
};
Twist lookahead_twist(const Eigen::Vector2d& velocity_mps, double heading_rad, double lookahead_m);

}  // namespace conav::guidance
