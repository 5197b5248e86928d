#include "server/core/guidance/cbf_filter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "server/core/common/check.h"

namespace conav::guidance {

void validate(const CbfParams& p) {
  CONAV_THROW_UNLESS(std::isfinite(p.q) && p.q > 0.0, "cbf: q must be > 0, got " << p.q);
  CONAV_THROW_UNLESS(std::isfinite(p.d_safe_m2) && p.d_safe_m2 >= 0.0,
                     "cbf: d_safe_m2 must be >= 0, got " << p.d_safe_m2);
  CONAV_THROW_UNLESS(
      std::isfinite(p.robot_radius_m) && p.robot_radius_m >= 0.0 && p.robot_radius_m <= 2.0,
      "cbf: robot_radius_m must be in [0, 2], got " << p.robot_radius_m);
  CONAV_THROW_UNLESS(std::isfinite(p.max_speed_mps) && p.max_speed_mps > 0.0,
                     "cbf: max_speed_mps must be > 0, got " << p.max_speed_mps);
  CONAV_THROW_UNLESS(p.speed_polygon_sides >= 4 && p.speed_polygon_sides <= 64,
                     "cbf: speed_polygon_sides must be in [4, 64], got " << p.speed_polygon_sides);
  CONAV_THROW_UNLESS(std::isfinite(p.lookahead_m) && p.lookahead_m > 0.0 && p.lookahead_m <= 2.0,
                     "cbf: lookahead_m must be in (0, 2], got " << p.lookahead_m);
  CONAV_THROW_UNLESS(std::isfinite(p.braking_decel_mps2) && p.braking_decel_mps2 >= 0.0,
                     "cbf: braking_decel_mps2 must be >= 0, got " << p.braking_decel_mps2);
  CONAV_THROW_UNLESS(std::isfinite(p.max_yaw_rate_radps) && p.max_yaw_rate_radps > 0.0 &&
                         p.max_yaw_rate_radps <= 20.0,
                     "cbf: max_yaw_rate_radps must be in (0, 20], got " << p.max_yaw_rate_radps);
}

CbfFilter::CbfFilter(const CbfParams& params, std::size_t expected_obstacles) : params_(params) {
  validate(params_);
  const int n = params_.speed_polygon_sides;
  // Vertices at angles 2 pi k / n on the disk; side normals halfway between them.
  for (int k = 0; k < n; ++k) {
    const double a = (2.0 * k + 1.0) * std::numbers::pi / n;
    polygon_.emplace_back(std::cos(a), std::sin(a));
  }
  polygon_offset_ = params_.max_speed_mps * std::cos(std::numbers::pi / n);
  reserve(expected_obstacles);
}

void CbfFilter::reserve(std::size_t obstacles) {
  constraints_.reserve(obstacles + std::max<std::size_t>(polygon_.size(), 4));
}

double CbfFilter::barrier(const Eigen::Vector2d& x, const MovingCircle& o) const {
  const double r = barrier_radius_m(o.radius_m, params_);
  return (x - o.center).squaredNorm() - r * r - params_.d_safe_m2;
}

CbfResult CbfFilter::filter(const Eigen::Vector2d& x, const Eigen::Vector2d& u_nominal,
                            std::span<const MovingCircle> obstacles) {
  CbfResult result;
  result.min_barrier = std::numeric_limits<double>::infinity();
  constraints_.clear();
  for (const MovingCircle& o : obstacles) {
    const double h = barrier(x, o);
    result.min_barrier = std::min(result.min_barrier, h);
    const Eigen::Vector2d a = 2.0 * (x - o.center);
    // 2 (x - o)^T (u - v) + q h >= 0   <=>   a . u >= a . v - q h.
    const double b = (params_.use_obstacle_velocity ? a.dot(o.velocity_mps) : 0.0) - params_.q * h;
    constraints_.push_back(HalfPlane{a, b});
  }
  const std::size_t num_obstacles = constraints_.size();
  for (const Eigen::Vector2d& n : polygon_) constraints_.push_back(HalfPlane{-n, -polygon_offset_});
  solve(u_nominal, num_obstacles, result);
  return result;
}

double CbfFilter::lookahead_barrier(const Eigen::Vector2d& p, const MovingCircle& o,
                                    const Eigen::Vector2d& p_velocity) const {
  const double r = barrier_radius_m(o.radius_m, params_);
  double rho_l = std::sqrt(r * r + params_.d_safe_m2) + params_.lookahead_m;
  const Eigen::Vector2d d = p - o.center;
  const double distance = d.norm();
  if (params_.braking_decel_mps2 > 0.0 && distance > 0.0) {
    // The closing speed counts the obstacle's own motion: a unicycle cannot step aside, so
    // it must start to keep away from what comes at it as early as from what it drives at.
    const double closing = std::max(0.0, -d.dot(p_velocity - o.velocity_mps) / distance);
    rho_l += closing * closing / (2.0 * params_.braking_decel_mps2);
  }
  return d.squaredNorm() - rho_l * rho_l;
}

CbfResult CbfFilter::filter_lookahead(const Eigen::Vector2d& position_m, double heading_rad,
                                      const Eigen::Vector2d& u_nominal,
                                      std::span<const MovingCircle> obstacles,
                                      const Eigen::Vector2d& p_velocity) {
  CbfResult result;
  result.min_barrier = std::numeric_limits<double>::infinity();
  constraints_.clear();
  const Eigen::Vector2d e(std::cos(heading_rad), std::sin(heading_rad));
  const Eigen::Vector2d left(-e.y(), e.x());
  const Eigen::Vector2d p = position_m + params_.lookahead_m * e;
  for (const MovingCircle& o : obstacles) {
    const double h = lookahead_barrier(p, o, p_velocity);
    result.min_barrier = std::min(result.min_barrier, h);
    const Eigen::Vector2d a = 2.0 * (p - o.center);
    const double b = (params_.use_obstacle_velocity ? a.dot(o.velocity_mps) : 0.0) - params_.q * h;
    constraints_.push_back(HalfPlane{a, b});
  }
  const std::size_t num_obstacles = constraints_.size();
  num_obstacles_ = num_obstacles;
  // U at p: e . u = v in [-max_speed, max_speed], left . u = l omega in +-l max_yaw_rate.
  const double lateral = params_.lookahead_m * params_.max_yaw_rate_radps;
  constraints_.push_back(HalfPlane{-e, -params_.max_speed_mps});
  constraints_.push_back(HalfPlane{e, -params_.max_speed_mps});
  constraints_.push_back(HalfPlane{-left, -lateral});
  constraints_.push_back(HalfPlane{left, -lateral});
  solve(u_nominal, num_obstacles, result);
  return result;
}

Eigen::Vector2d CbfFilter::least_violating_lookahead(const Eigen::Vector2d& u_nominal,
                                                     double heading_rad) const {
  const Eigen::Vector2d e(std::cos(heading_rad), std::sin(heading_rad));
  const Eigen::Vector2d left(-e.y(), e.x());
  const double lateral = params_.lookahead_m * params_.max_yaw_rate_radps;
  constexpr int kSteps = 10;  // 21 values per axis, the corners and the centre among them.
  Eigen::Vector2d best = Eigen::Vector2d::Zero();
  double best_slack = -std::numeric_limits<double>::infinity();
  double best_distance = std::numeric_limits<double>::infinity();
  for (int i = -kSteps; i <= kSteps; ++i) {
    for (int j = -kSteps; j <= kSteps; ++j) {
      const Eigen::Vector2d u =
          (params_.max_speed_mps * i / kSteps) * e + (lateral * j / kSteps) * left;
      double slack = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < num_obstacles_; ++k) {
        const HalfPlane& c = constraints_[k];
        const double n = c.a.norm();
        if (n > 0.0) slack = std::min(slack, (c.a.dot(u) - c.b) / n);
      }
      const double distance = (u - u_nominal).squaredNorm();
      if (slack > best_slack + 1e-12 || (slack >= best_slack - 1e-12 && distance < best_distance)) {
        best = u;
        best_slack = slack;
        best_distance = distance;
      }
    }
  }
  return best;
}

void CbfFilter::solve(const Eigen::Vector2d& u_nominal, std::size_t num_obstacles,
                      CbfResult& result) const {
  QpSolution s = solve_qp2d(u_nominal, constraints_);
  if (s.status == QpStatus::kInfeasible) {
    result.outcome = CbfOutcome::kSpeedLimitDropped;
    s = solve_qp2d(u_nominal, std::span<const HalfPlane>(constraints_.data(), num_obstacles));
  }
  if (s.status == QpStatus::kInfeasible) {
    result.outcome = CbfOutcome::kStopped;
    return;  // u = 0.
  }
  result.u = s.u;
  result.num_active = s.num_active;
  for (int i = 0; i < s.num_active; ++i) {
    result.active[i] = s.active[i] < num_obstacles ? s.active[i] : kSpeedLimitConstraint;
  }
}

}  // namespace conav::guidance
