#include "server/core/guidance/guidance.h"

#include <cmath>
#include <limits>

#include "server/core/common/check.h"
#include "server/core/guidance/clf.h"
#include "server/core/guidance/lookahead.h"

namespace conav::guidance {

Guidance::Guidance(const GuidanceParams& params, std::shared_ptr<const planning::PlannedTree> tree,
                   const geometry::Pose2& goal, std::size_t expected_obstacles,
                   planning::NodeId first_node)
    : params_(params), goal_(goal.position()), cbf_(params.cbf, expected_obstacles) {
  validate(params_);
  reserve_obstacles(expected_obstacles);
  CONAV_THROW_UNLESS(goal.is_finite(), "guidance: the goal must be finite");
  if (params_.mode != GuidanceMode::kDirect) {
    tracker_.emplace(std::move(tree), params_.lookahead_points, params_.d_max_m, first_node);
  }
}

ForceSetpoint setpoint_of(const GuidanceParams& p, const Eigen::Vector2d& u_target_mps,
                          double heading_rad) {
  ForceSetpoint s;
  s.u_target_mps = u_target_mps;
  s.heading_rad = heading_rad;
  s.k_f = p.k_f;
  s.k_v = p.k_v;
  s.k_omega = p.k_omega;
  s.zero_command_mps = p.zero_command_mps;
  s.max_force_n = p.max_force_n;
  s.turn_toward_safe_velocity = p.turn_toward_safe_velocity;
  s.lookahead_m = p.cbf_model == CbfModel::kLookahead ? p.cbf.lookahead_m : 0.0;
  return s;
}

planning::NodeId Guidance::reroute(const geometry::Pose2& pose,
                                   std::span<const MovingCircle> obstacles) {
  if (!tracker_ || !pose.is_finite()) return planning::kNoNode;
  RerouteParams r;
  r.d_safe_m2 = params_.cbf.d_safe_m2;
  r.robot_radius_m = params_.cbf.robot_radius_m;
  r.extra_ring_m = params_.cbf_model == CbfModel::kLookahead ? params_.cbf.lookahead_m : 0.0;
  return tracker_->reroute(control_point(pose.position(), pose.theta), obstacles, r)
             ? tracker_->path().first_node()
             : planning::kNoNode;
}

Eigen::Vector2d Guidance::control_point(const Eigen::Vector2d& position_m,
                                        double heading_rad) const {
  return params_.cbf_model == CbfModel::kLookahead
             ? lookahead_point(position_m, heading_rad, params_.cbf.lookahead_m)
             : position_m;
}

GuidanceOutput Guidance::step(const GuidanceInput& in, std::span<const MovingCircle> obstacles,
                              const std::optional<geometry::Pose2>& measured_pose) {
  GuidanceOutput out;
  out.min_barrier_m2 = std::numeric_limits<double>::infinity();
  // The set-point's constants once per step; its target and no_force are line 8's.
  out.setpoint = setpoint_of(params_, Eigen::Vector2d::Zero(), in.heading_rad);
  out.setpoint.no_force = true;  // Until line 8 is reached.
  bool finite = in.position_m.allFinite() && std::isfinite(in.heading_rad) &&
                std::isfinite(in.speed_mps) && std::isfinite(in.yaw_rate_radps) &&
                in.u_ref_mps.allFinite() && (!measured_pose || measured_pose->is_finite());
  for (const MovingCircle& o : obstacles) {
    finite =
        finite && o.center.allFinite() && std::isfinite(o.radius_m) && o.velocity_mps.allFinite();
  }
  if (!finite) {
    out.invalid_input = true;
    return out;
  }
  const bool lookahead = params_.cbf_model == CbfModel::kLookahead;
  const Eigen::Vector2d x = control_point(in.position_m, in.heading_rad);
  out.control_point_m = x;
  const Eigen::Vector2d p_velocity =
      lookahead ? lookahead_velocity(in.speed_mps, in.yaw_rate_radps, in.heading_rad,
                                     params_.cbf.lookahead_m)
                : Eigen::Vector2d::Zero();
  const Eigen::Vector2d measured =
      measured_pose ? control_point(measured_pose->position(), measured_pose->theta) : x;
  if ((measured - goal_).norm() < params_.goal_tolerance_m) {  // Line 2: done.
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
      out.min_barrier_m2 =
          std::min(out.min_barrier_m2,
                   lookahead ? cbf_.lookahead_barrier(x, o, p_velocity) : cbf_.barrier(x, o));
    }
  } else {
    std::span<const MovingCircle> constrained = obstacles;
    if (lookahead) {
      with_predictions(obstacles, kPredictions, kPredictionStepS, predicted_, &predicted_of_);
      constrained = predicted_;
    }
    const CbfResult c = lookahead ? cbf_.filter_lookahead(in.position_m, in.heading_rad,
                                                          out.u_clf_mps, constrained, p_velocity)
                                  : cbf_.filter(x, out.u_clf_mps, obstacles);
    out.u_cbf_mps = c.u;
    if (lookahead && c.outcome != CbfOutcome::kSolved) {
      // Nothing within the unicycle's limits keeps every barrier (a person pinning the robot
      // to a wall): rather than a velocity it cannot reach (the limits dropped) or standing
      // still while it closes (u = 0), the reachable one that violates the worst barrier
      // least, all counted, as the shield answers: backing away or turning along the wall.
      out.u_cbf_mps = cbf_.least_violating_lookahead(out.u_clf_mps, in.heading_rad);
    }
    out.min_barrier_m2 = c.min_barrier;
    out.num_active = c.num_active;
    out.active = c.active;
    if (constrained.size() > obstacles.size()) {
      // The barriers now, not at the predicted positions; a prediction's constraint is its
      // obstacle's.
      out.min_barrier_m2 = std::numeric_limits<double>::infinity();
      for (const MovingCircle& o : obstacles) {
        out.min_barrier_m2 = std::min(out.min_barrier_m2, cbf_.lookahead_barrier(x, o, p_velocity));
      }
      for (std::uint8_t i = 0; i < out.num_active; ++i) {
        const std::uint32_t a = out.active[i];
        if (a != kSpeedLimitConstraint && a >= obstacles.size()) {
          out.active[i] = predicted_of_[a - obstacles.size()];
        }
      }
    }
    out.cbf_outcome = c.outcome;
    out.qp_infeasible = c.outcome != CbfOutcome::kSolved;
  }

  // Lines 8-11: the force, none while the pilot commands zero.
  out.setpoint.u_target_mps = out.u_cbf_mps;
  out.setpoint.no_force = false;
  const SetpointForce f = force_at(out.setpoint, in.u_ref_mps);
  out.raw_force_n = f.raw_force_n;
  out.force_n = f.force_n;
  out.haptic = f.haptic;
  out.zero_command = f.zero_command;
  return out;
}

}  // namespace conav::guidance
