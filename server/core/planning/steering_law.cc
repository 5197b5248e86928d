#include "server/core/planning/steering_law.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "server/core/common/check.h"
#include "server/core/geometry/angle.h"

namespace conav::planning {

using geometry::Pose2;
using geometry::wrap_angle;

void validate(const SteeringParams& p) {
  CONAV_THROW_UNLESS(std::isfinite(p.metric.k_phi) && p.metric.k_phi > 0.0,
                     "steering: k_phi must be > 0, got " << p.metric.k_phi);
  CONAV_THROW_UNLESS(std::isfinite(p.metric.k_delta) && p.metric.k_delta > 0.0,
                     "steering: k_delta must be > 0, got " << p.metric.k_delta);
  CONAV_THROW_UNLESS(std::isfinite(p.beta) && p.beta >= 0.0,
                     "steering: beta must be >= 0, got " << p.beta);
  CONAV_THROW_UNLESS(std::isfinite(p.lambda) && p.lambda > 0.0,
                     "steering: lambda must be > 0, got " << p.lambda);
  CONAV_THROW_UNLESS(std::isfinite(p.step_m) && p.step_m > 0.0 && p.step_m <= 1.0,
                     "steering: step_m must be in (0, 1] m, got " << p.step_m);
  CONAV_THROW_UNLESS(std::isfinite(p.tolerance_m) && p.tolerance_m > 0.0 && p.tolerance_m <= 1.0,
                     "steering: tolerance_m must be in (0, 1] m, got " << p.tolerance_m);
  CONAV_THROW_UNLESS(
      std::isfinite(p.heading_tolerance_rad) && p.heading_tolerance_rad > 0.0 &&
          p.heading_tolerance_rad <= std::numbers::pi,
      "steering: heading_tolerance_rad must be in (0, pi], got " << p.heading_tolerance_rad);
  CONAV_THROW_UNLESS(
      std::isfinite(p.max_turn_per_step_rad) && p.max_turn_per_step_rad > 0.0 &&
          p.max_turn_per_step_rad <= 0.5,
      "steering: max_turn_per_step_rad must be in (0, 0.5], got " << p.max_turn_per_step_rad);
  CONAV_THROW_UNLESS(std::isfinite(p.max_curvature_1pm) && p.max_curvature_1pm > 0.0,
                     "steering: max_curvature_1pm must be > 0, got " << p.max_curvature_1pm);
  CONAV_THROW_UNLESS(std::isfinite(p.max_length_factor) && p.max_length_factor > 1.0,
                     "steering: max_length_factor must be > 1, got " << p.max_length_factor);
}

SteeringLaw::SteeringLaw(const SteeringParams& params) : params_(params) { validate(params_); }

double SteeringLaw::curvature(const Pose2& robot, const Pose2& target) const {
  const EgoPolar e = egopolar(robot, target);
  if (e.r <= 0.0) return 0.0;
  const double k_phi = params_.metric.k_phi;
  const double z = e.delta - target_heading_offset(e.phi, params_.metric);
  const double kp = k_phi * e.phi;
  const double kappa =
      -(params_.metric.k_delta * z + (1.0 + k_phi / (1.0 + kp * kp)) * std::sin(e.delta)) / e.r;
  return std::clamp(kappa, -params_.max_curvature_1pm, params_.max_curvature_1pm);
}

UnicycleCommand SteeringLaw::command(const Pose2& robot, const Pose2& target,
                                     double max_speed_mps) const {
  const double kappa = curvature(robot, target);
  const double v = max_speed_mps / (1.0 + params_.beta * std::pow(std::abs(kappa), params_.lambda));
  return UnicycleCommand{v, kappa * v};
}

SteerOutcome SteeringLaw::steer(const Pose2& from, const Pose2& to, std::vector<Pose2>& out) const {
  out.clear();
  out.push_back(from);
  const double limit_m = params_.max_length_factor *
                         std::max(park_kuipers_distance(from, to, params_.metric), params_.step_m);
  SteerOutcome outcome;
  Pose2 p = from;
  double r = std::hypot(to.x - p.x, to.y - p.y);
  const auto arrived = [&] {
    return r < params_.tolerance_m &&
           std::abs(wrap_angle(p.theta - to.theta)) <= params_.heading_tolerance_rad;
  };
  while (!arrived()) {
    if (outcome.length_m >= limit_m) {
      outcome.position_error_m = r;
      outcome.heading_error_rad = std::abs(wrap_angle(p.theta - to.theta));
      return outcome;
    }
    const double kappa = curvature(p, to);
    // Shorter steps near the target, so the last one cannot jump past it (but not below the
    // tolerance, so a pass with the wrong heading moves on), and in tight turns, so no step
    // turns by more than max_turn_per_step_rad.
    const double s = std::min({params_.step_m, std::max(r, params_.tolerance_m),
                               params_.max_turn_per_step_rad / std::abs(kappa)});
    const double half_turn = 0.5 * kappa * s;
    // Chord of a constant-curvature arc: length s * sinc(kappa s / 2), along the mid heading.
    const double chord = std::abs(half_turn) < 1e-9 ? s : s * std::sin(half_turn) / half_turn;
    const double mid = p.theta + half_turn;
    p.x += chord * std::cos(mid);
    p.y += chord * std::sin(mid);
    p.theta = wrap_angle(p.theta + 2.0 * half_turn);
    outcome.length_m += s;
    out.push_back(p);
    r = std::hypot(to.x - p.x, to.y - p.y);
  }
  outcome.reached = true;
  outcome.position_error_m = r;
  outcome.heading_error_rad = std::abs(wrap_angle(p.theta - to.theta));
  // Close the remaining gap (< tolerance_m) so that consecutive edges join exactly.
  if (!(out.back() == to)) out.push_back(to);
  return outcome;
}

}  // namespace conav::planning
