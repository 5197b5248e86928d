#include "server/core/guidance/shield.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace conav::guidance {
namespace {

/// A command the shield moved by less than this is the pilot's own (round-off).
constexpr double kUnchanged = 1e-9;

/// The look-ahead shield's CBF: what comes at the robot counts, with the shield's margin.
CbfParams shield_cbf(const GuidanceParams& params) {
  CbfParams p = params.cbf;
  if (params.cbf_model == CbfModel::kLookahead) {
    p.use_obstacle_velocity = true;
    p.braking_decel_mps2 = params.shield_braking_decel_mps2;
  }
  return p;
}

}  // namespace

Shield::Shield(const GuidanceParams& params, std::size_t expected_obstacles)
    : model_(params.cbf_model), cbf_(shield_cbf(params), expected_obstacles) {
  backup_.max_speed_mps = params.cbf.max_speed_mps;
  backup_.max_yaw_rate_radps = params.cbf.max_yaw_rate_radps;
  backup_.accel_mps2 = params.shield_accel_mps2;
  backup_.yaw_accel_radps2 = params.shield_yaw_accel_radps2;
  backup_.d_safe_m2 = params.cbf.d_safe_m2;
  backup_.robot_radius_m = params.cbf.robot_radius_m;
  reserve_obstacles(expected_obstacles);
}

Twist Shield::with_a_way_out(const geometry::Pose2& pose, const Twist& measured,
                             const Twist& cbf_twist, std::span<const MovingCircle> obstacles) {
  const CbfParams& p = cbf_.params();
  // Nearby obstacles only: what cannot come near within the horizon does not matter.
  near_.clear();
  for (const MovingCircle& o : obstacles) {
    const double reach =
        (backup_.hold_s + backup_.horizon_s) * (p.max_speed_mps + o.velocity_mps.norm()) +
        std::sqrt(barrier_radius_m(o.radius_m, p) * barrier_radius_m(o.radius_m, p) + p.d_safe_m2);
    if ((o.center - pose.position()).norm() < reach) near_.push_back(o);
  }
  const auto margin = [&](const Twist& command) {
    return backup_margin(pose, measured, command, near_, backup_);
  };
  const double cbf_margin = near_.empty() ? 0.0 : margin(cbf_twist);
  // Riding a barrier's edge is the CBF's business: the check takes over when the CBF's
  // command leaves no way out by more than kTolerance, and hands back only once it leaves one
  // again, so the robot does not flick between the two.
  constexpr double kTolerance = 0.05;
  escaping_ = !near_.empty() && cbf_margin < (escaping_ ? 0.0 : -kTolerance);
  if (!escaping_) {
    last_escape_.reset();
    return cbf_twist;
  }
  // The command that leaves the best way out (every margin above -kTolerance counts the
  // same), the nearest to the CBF's among equals: the backups themselves, and turning on the
  // spot or at half speed.
  const double vm = p.max_speed_mps, wm = p.max_yaw_rate_radps;
  const Twist candidates[] = {{0, 0},     {vm, 0}, {-vm, 0}, {vm, wm},     {vm, -wm},    {-vm, wm},
                              {-vm, -wm}, {0, wm}, {0, -wm}, {vm / 2, wm}, {vm / 2, -wm}};
  Twist best = cbf_twist;
  double best_margin = std::min(-kTolerance, cbf_margin);
  double best_distance = 0.0;
  for (const Twist& c : candidates) {
    const double m = std::min(-kTolerance, margin(c));
    const double d = std::hypot(c.speed_mps - cbf_twist.speed_mps,
                                p.lookahead_m * (c.yaw_rate_radps - cbf_twist.yaw_rate_radps));
    if (m > best_margin + 1e-9 || (m > best_margin - 1e-9 && d < best_distance)) {
      best = c;
      best_margin = m;
      best_distance = d;
    }
  }
  // Committed: the escape chosen last stays unless another is clearly better (two nearly
  // equal escapes taken in turn, step after step, leave the base doing neither: seen).
  constexpr double kStickM = 0.03;
  if (last_escape_ && std::min(-kTolerance, margin(*last_escape_)) > best_margin - kStickM) {
    best = *last_escape_;
  }
  last_escape_ = best;
  return best;
}

ShieldResult Shield::filter(const geometry::Pose2& pose, double v, double w,
                            std::span<const MovingCircle> obstacles, const Twist& now) {
  const CbfParams& p = cbf_.params();
  ShieldResult r;
  if (!pose.is_finite() || !std::isfinite(v) || !std::isfinite(w)) {
    r.shielded = true;  // Nothing safe can come of it: stop.
    return r;
  }
  const Eigen::Vector2d x = pose.position();
  if (model_ == CbfModel::kLookahead) {
    const Twist pilot{std::clamp(v, -p.max_speed_mps, p.max_speed_mps),
                      std::clamp(w, -p.max_yaw_rate_radps, p.max_yaw_rate_radps)};
    const Eigen::Vector2d u_ref =
        lookahead_velocity(pilot.speed_mps, pilot.yaw_rate_radps, pose.theta, p.lookahead_m);
    // A twist not reported (or not finite) counts as standing still.
    const Twist measured =
        std::isfinite(now.speed_mps) && std::isfinite(now.yaw_rate_radps) ? now : Twist{};
    const Eigen::Vector2d p_velocity =
        lookahead_velocity(measured.speed_mps, measured.yaw_rate_radps, pose.theta, p.lookahead_m);
    with_predictions(obstacles, kPredictions, kPredictionStepS, predicted_);
    const CbfResult c = cbf_.filter_lookahead(x, pose.theta, u_ref, predicted_, p_velocity);
    // Nothing safe within the robot's limits (an obstacle closing in faster than it can give
    // way): the least unsafe command within them, rather than standing in the way or
    // fleeing one obstacle into another.
    r.twist = lookahead_twist(
        c.outcome == CbfOutcome::kSolved ? c.u : cbf_.least_violating_lookahead(u_ref, pose.theta),
        pose.theta, p.lookahead_m);
    r.twist.speed_mps = std::clamp(r.twist.speed_mps, -p.max_speed_mps, p.max_speed_mps);
    r.twist.yaw_rate_radps =
        std::clamp(r.twist.yaw_rate_radps, -p.max_yaw_rate_radps, p.max_yaw_rate_radps);
    r.twist = with_a_way_out(pose, measured, r.twist, obstacles);
    r.shielded = std::abs(r.twist.speed_mps - pilot.speed_mps) > kUnchanged ||
                 std::abs(r.twist.yaw_rate_radps - pilot.yaw_rate_radps) > kUnchanged;
    return r;
  }
  // The point model: a_i v >= b_i with a_i = 2 (x - o_i)^T e, b_i = 2 (x - o_i)^T v_i - q h_i.
  const Eigen::Vector2d e = pose.heading();
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool feasible = true;
  for (const MovingCircle& o : obstacles) {
    const double h = cbf_.barrier(x, o);
    const Eigen::Vector2d d = 2.0 * (x - o.center);
    const double a = d.dot(e);
    const double b = (p.use_obstacle_velocity ? d.dot(o.velocity_mps) : 0.0) - p.q * h;
    if (a > 1e-12) {
      lo = std::max(lo, b / a);
    } else if (a < -1e-12) {
      hi = std::min(hi, b / a);
    } else if (b > 0.0) {
      feasible = false;  // Sideways to it and already inside: no speed helps.
    }
  }
  r.twist = {0.0, w};
  if (feasible && lo <= hi) r.twist.speed_mps = std::clamp(v, lo, hi);
  r.shielded = std::abs(r.twist.speed_mps - v) > kUnchanged;
  return r;
}

}  // namespace conav::guidance
