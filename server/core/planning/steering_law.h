#pragma once

#include <vector>

#include "server/core/geometry/pose2.h"
#include "server/core/planning/egopolar.h"

namespace conav::planning {

/// Parameters of the Park & Kuipers steering law and of its discretisation.
struct SteeringParams {
  MetricParams metric;
  /// Speed law v = v_max / (1 + beta |kappa|^lambda) (Park & Kuipers 2011). beta >= 0.
  double beta = 0.4;
  /// Exponent of the speed law; > 0.
  double lambda = 2.0;
  /// Arc length between consecutive trajectory points (m); > 0.
  double step_m = 0.05;
  /// A trajectory has arrived once its position is this close to the target's (m); > 0.
  double tolerance_m = 0.05;
  /// ... and its heading this close to the target's (rad); in (0, pi]. Passing the target
  /// with the wrong heading is not arriving: the law goes round again.
  double heading_tolerance_rad = 0.35;
  /// Heading change allowed in one step (rad); in tight turns steps shrink below step_m so the
  /// discretised trajectory follows the arc. In (0, 0.5].
  double max_turn_per_step_rad = 0.1;
  /// Curvature bound |kappa| <= this (1/m): the tightest turn the robot may be asked for.
  double max_curvature_1pm = 10.0;
  /// Give up when the arc grows past this many times the Park & Kuipers distance; > 1.
  double max_length_factor = 2.0;
};

/// @throws std::invalid_argument when a value is outside its documented range.
void validate(const SteeringParams& params);

/// A unicycle command: forward speed (m/s) and yaw rate (rad/s, counter-clockwise).
struct UnicycleCommand {
  double speed_mps = 0.0;
  double yaw_rate_radps = 0.0;
};

/// How one integration of the law ended.
struct SteerOutcome {
  bool reached = false;   ///< Within tolerance_m and heading_tolerance_rad before the limit.
  double length_m = 0.0;  ///< Arc length integrated.
  double heading_error_rad = 0.0;  ///< |wrap(theta - theta_target)| at the last integrated point.
  double position_error_m = 0.0;   ///< Distance to the target at the last integrated point.
};

/// The Park & Kuipers (2011) feedback law that drives a unicycle to a target pose. In the
/// coordinates of egopolar.h, with z = delta - atan(-k_phi phi):
///   kappa = -(1/r) [k_delta z + (1 + k_phi / (1 + (k_phi phi)^2)) sin(delta)],
///   omega = kappa v,   v = v_max / (1 + beta |kappa|^lambda),
/// which makes z' = -(v/r) k_delta z (z -> 0 fast) and then phi -> 0 (the robot arrives along
/// the target's heading). kappa is clamped to +-max_curvature_1pm.
class SteeringLaw {
 public:
  /// @throws std::invalid_argument when `params` fails validate().
  explicit SteeringLaw(const SteeringParams& params);

  const SteeringParams& params() const { return params_; }

  /// Path curvature (1/m) the law asks for at `robot`, clamped; 0 at the target itself.
  double curvature(const geometry::Pose2& robot, const geometry::Pose2& target) const;

  /// The unicycle command for a robot limited to `max_speed_mps`.
  UnicycleCommand command(const geometry::Pose2& robot, const geometry::Pose2& target,
                          double max_speed_mps) const;

  /// Integrates the law from `from` toward `to` in arcs of step_m (exact constant-curvature
  /// arcs), writing the poses into `out` (cleared first): out.front() == from, and consecutive
  /// points are at most step_m apart. When the target is reached, `to` itself is appended after
  /// the last integrated point (which is within tolerance_m of it), so consecutive edges join
  /// exactly. `out` keeps its capacity: reuse it to avoid allocation.
  SteerOutcome steer(const geometry::Pose2& from, const geometry::Pose2& to,
                     std::vector<geometry::Pose2>& out) const;

 private:
  SteeringParams params_;
};

}  // namespace conav::planning
