#pragma once

#include <Eigen/Core>

namespace conav::stylus {

/// A virtual agreeable pilot's hand on the stylus, letting it yield to the rendered force:
/// forward as x' = c_x F_x (the device-space form of seed eq. (10)), sideways as
/// y' = c_y F_y - y / relax (a hand that relaxes the turn toward the centre: without it the
/// turn would integrate the heading error twice and the robot would weave), inside the
/// workspace. It starts pushed forward by `engage_m`: at a centred stylus the guidance renders
/// no force (Algorithm 1, line 8), so a pilot who never moved it would never start.
struct StylusHand {
  double forward_compliance = 0.02;  ///< c_x: stylus speed per newton (m/s per N).
  double lateral_compliance = 0.1;   ///< c_y.
  double lateral_relax_s = 0.3;      ///< relax.
  double workspace_m = 0.08;         ///< |x|, |y| limit.
  double engage_m = 0.03;            ///< Initial forward push.
  /// With no force at all on the stylus (the guidance renders none at a zero command,
  /// Algorithm 1 line 8), the hand returns toward the forward push at rate 1 / reengage_s: a
  /// pilot whom the CBF braked to a stop in front of an obstacle pushes on again once it has
  /// passed, as a person would. 0: never (the study's pilot, as the seed's, waits for ever).
  double reengage_s = 1.0;

  /// Where the hand holds the stylus before any force.
  Eigen::Vector3d initial_position() const { return {engage_m, 0.0, 0.0}; }
  /// One Euler step of length dt_s under the rendered force (non-finite force: none).
  void step(Eigen::Vector3d& position_m, const Eigen::Vector3d& force_n, double dt_s) const;
  /// Moves the stylus toward `target_m` at rate 1 / `time_constant_s`, ignoring any force (a
  /// pilot with a will of their own), inside the workspace.
  void steer_to(Eigen::Vector3d& position_m, const Eigen::Vector3d& target_m,
                double time_constant_s, double dt_s) const;
};

}  // namespace conav::stylus
