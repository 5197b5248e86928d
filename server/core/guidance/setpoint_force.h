#pragma once

#include <Eigen/Core>

#include "server/core/geometry/pose2.h"
#include "server/core/guidance/haptic_split.h"

namespace conav::guidance {

/// Everything of one guidance step that the force needs besides the pilot's command: the
/// spring's set-point (u_cbf of eq. (8), or u_clf in the CLF-only baseline) and the constants
/// that turn it into a force. u_cbf does not depend on u_ref (the QP filters u_clf), so a
/// station far from the server can keep the latest set-point and render
/// F = k_f (u_target - u_ref(now)) at the device's rate: only the set-point is as old as the
/// link, the stiffness is not.
struct ForceSetpoint {
  Eigen::Vector2d u_target_mps = Eigen::Vector2d::Zero();
  double heading_rad = 0.0;  ///< The robot's heading the step saw (for u_ref and the split).
  double k_f = 10.0;
  double k_v = 1.0;
  double k_omega = 1.0;
  double zero_command_mps = 1e-6;  ///< Algorithm 1, line 8.
  /// The most force (N) of F_v and of F_omega each: guidance.max_force_n, the bound on every
  /// force the server sends, which a station rendering locally applies to its own too.
  double max_force_n = 25.0;
  bool turn_toward_safe_velocity = false;
  /// The CBF model's look-ahead distance l (m): 0 for the point model, where a unicycle
  /// command enters as u_ref = v e(theta); > 0 for the look-ahead model, where it enters as
  /// p's velocity R(theta) [v, l omega] (command_velocity()).
  double lookahead_m = 0.0;
  /// No force at all: at the goal (Algorithm 1, line 2), or nothing usable behind it.
  bool no_force = false;
};

/// The force of one set-point and one command.
struct SetpointForce {
  Eigen::Vector2d force_n = Eigen::Vector2d::Zero();      ///< F, with line 8 applied.
  Eigen::Vector2d raw_force_n = Eigen::Vector2d::Zero();  ///< k_f (u_target - u_ref).
  HapticForce haptic;                                     ///< force_n on the stylus axes.
  bool zero_command = false;                              ///< u_ref = 0 (line 8).
};

/// Algorithm 1's lines 8-11 and the §IV-B split for the command `u_ref_mps` (map frame): the
/// only implementation, used by the server's step and by stations that render locally.
SetpointForce force_at(const ForceSetpoint& setpoint, const Eigen::Vector2d& u_ref_mps);

/// A planar force `force_n` on the stylus axes as `setpoint` splits it: the §IV-B split at its
/// heading, and the turn cue it asks for.
HapticForce haptic_of(const ForceSetpoint& setpoint, const Eigen::Vector2d& force_n);

/// Where a unicycle at `pose` moving at (speed, yaw rate) is `horizon_s` later (the exact arc).
geometry::Pose2 predict_pose(const geometry::Pose2& pose, double speed_mps, double yaw_rate_radps,
                             double horizon_s);

/// A unicycle command's u_ref in the point model: v [cos theta, sin theta].
Eigen::Vector2d unicycle_u_ref(double speed_mps, double heading_rad);

/// The unicycle command (v, omega)'s u_ref for `setpoint`'s model at its heading: the point
/// model's v e(theta), or the look-ahead point's R(theta) [v, l omega]. The server's step and
/// a station rendering locally both take u_ref from here, so they feel the same force.
Eigen::Vector2d command_velocity(const ForceSetpoint& setpoint, double speed_mps,
                                 double yaw_rate_radps);

}  // namespace conav::guidance
