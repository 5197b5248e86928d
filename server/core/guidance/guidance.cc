#include "server/core/guidance/guidance.h"

#include <cmath>
#include <limits>

#include "server/core/common/check.h"
#include "server/core/guidance/clf.h"

namespace conav::guidance {

Guidance::Guidance(const GuidanceParams& params, std::shared_ptr<const planning::PlannedTree> tree,
                   const geometry::Pose2& goal, std::size_t expected_obstacles,
                   planning::NodeId first_node)
    : params_(params), goal_(goal.position()), cbf_(params.cbf, expected_obstacles) {
  validate(params_);
  CONAV_THROW_UNLESS(goal.is_finite(), "guidance: the goal must be finite");
  if (params_.mode != GuidanceMode::kDirect) {
    tracker_.emplace(std::move(tree), params_.lookahead_points, params_.d_max_m, first_node);
  }
}

GuidanceOutput Guidance::step(const GuidanceInput& in, std::span<const MovingCircle> obstacles) {
  GuidanceOutput out;
  out.min_barrier_m2 = std::numeric_limits<double>::infinity();
  bool finite =
      in.position_m.allFinite() && std::isfinite(in.heading_rad) && in.u_ref_mps.allFinite();
  for (const MovingCircle& o : obstacles) {
    finite =
        finite && o.center.allFinite() && std::isfinite(o.radius_m) && o.velocity_mps.allFinite();
  }
  if (!finite) {
    out.invalid_input = true;
    return out;
  }
  const Eigen::Vector2d& x = in.position_m;
  if ((x - goal_).norm() < params_.goal_tolerance_m) {  // Line 2: done.
    out.at_goal = true;
    out.temp_goal_m = goal_;
    return out;
  }

  // Line 4: the temporary goal (Algorithm 2), or x_f itself without a tree.
  if (tracker_) {
    const TempGoal g = tracker_->update(x);
    out.temp_goal_m = g.point_m;
    out.path_id = g.path_id;
    out.distance_to_path_m = g.distance_to_path_m;
    out.new_path = g.new_path;
  } else {
    out.temp_goal_m = goal_;
    out.distance_to_path_m = (x - goal_).norm();
  }

  // Lines 5-6: CLF (5)-(6); line 7: CBF-QP (8), skipped by the CLF-only baseline (11).
  out.u_clf_mps = clf_control(x, out.temp_goal_m, params_.p, params_.cbf.max_speed_mps);
  if (params_.mode == GuidanceMode::kClfOnly) {
    out.u_cbf_mps = out.u_clf_mps;
    for (const MovingCircle& o : obstacles) {
      out.min_barrier_m2 = std::min(out.min_barrier_m2, cbf_.barrier(x, o));
    }
  } else {
    const CbfResult c = cbf_.filter(x, out.u_clf_mps, obstacles);
    out.u_cbf_mps = c.u;
    out.min_barrier_m2 = c.min_barrier;
    out.num_active = c.num_active;
    out.active = c.active;
    out.cbf_outcome = c.outcome;
    out.qp_infeasible = c.outcome != CbfOutcome::kSolved;
  }

  // Lines 8-11: the force, none while the pilot commands zero.
  out.raw_force_n = params_.k_f * (out.u_cbf_mps - in.u_ref_mps);
  out.zero_command = in.u_ref_mps.norm() <= params_.zero_command_mps;
  if (!out.zero_command) out.force_n = out.raw_force_n;
  out.haptic = split_force(out.force_n, in.heading_rad, params_.k_v, params_.k_omega);
  if (params_.turn_toward_safe_velocity && !out.zero_command) {
    const double c = std::cos(in.heading_rad), s = std::sin(in.heading_rad);
    const double lon = c * out.u_cbf_mps.x() + s * out.u_cbf_mps.y();
    const double lat = -s * out.u_cbf_mps.x() + c * out.u_cbf_mps.y();
    out.haptic.angular_n = lon == 0.0 && lat == 0.0 ? 0.0 : params_.k_omega * std::atan2(lat, lon);
  }
  return out;
}

}  // namespace conav::guidance
