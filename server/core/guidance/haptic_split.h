#pragma once

#include <Eigen/Core>

namespace conav::guidance {

/// The force on the stylus's two axes (seed §IV-B).
struct HapticForce {
  double linear_n = 0.0;   ///< F_v: along the forward/back axis (+ forward).
  double angular_n = 0.0;  ///< F_omega: along the left/right axis (+ left, counter-clockwise).
};

/// Splits a planar force F (map frame, N) for a robot at heading theta (rad):
///   F_v = k_v [cos t, sin t] . F,   F_omega = k_omega atan([-sin t, cos t] . F / [cos t, sin t] .
///   F).
/// The division is guarded: with no longitudinal component, F_omega = k_omega (pi/2) sign(lateral)
/// (the limit from the front), and 0 for F = 0. As the seed writes it, a force behind the robot
/// flips the turn's sign (the steering sense of a vehicle backing up).
HapticForce split_force(const Eigen::Vector2d& force_n, double heading_rad, double k_v,
                        double k_omega);

}  // namespace conav::guidance
