#include "server/core/guidance/cbf_filter.h"

#include <cmath>
#include <limits>
#include <numbers>

#include "server/core/common/check.h"

namespace conav::guidance {

void validate(const CbfParams& p) {
  CONAV_THROW_UNLESS(std::isfinite(p.q) && p.q > 0.0, "cbf: q must be > 0, got " << p.q);
  CONAV_THROW_UNLESS(std::isfinite(p.d_safe_m2) && p.d_safe_m2 >= 0.0,
                     "cbf: d_safe_m2 must be >= 0, got " << p.d_safe_m2);
  CONAV_THROW_UNLESS(std::isfinite(p.max_speed_mps) && p.max_speed_mps > 0.0,
                     "cbf: max_speed_mps must be > 0, got " << p.max_speed_mps);
  CONAV_THROW_UNLESS(p.speed_polygon_sides >= 4 && p.speed_polygon_sides <= 64,
                     "cbf: speed_polygon_sides must be in [4, 64], got " << p.speed_polygon_sides);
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
  constraints_.reserve(obstacles + polygon_.size());
}

double CbfFilter::barrier(const Eigen::Vector2d& x, const MovingCircle& o) const {
  return (x - o.center).squaredNorm() - o.radius_m * o.radius_m - params_.d_safe_m2;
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

  QpSolution s = solve_qp2d(u_nominal, constraints_);
  if (s.status == QpStatus::kInfeasible) {
    result.outcome = CbfOutcome::kSpeedLimitDropped;
    s = solve_qp2d(u_nominal, std::span<const HalfPlane>(constraints_.data(), num_obstacles));
  }
  if (s.status == QpStatus::kInfeasible) {
    result.outcome = CbfOutcome::kStopped;
    return result;  // u = 0.
  }
  result.u = s.u;
  result.num_active = s.num_active;
  for (int i = 0; i < s.num_active; ++i) {
    result.active[i] = s.active[i] < num_obstacles ? s.active[i] : kSpeedLimitConstraint;
  }
  return result;
}

}  // namespace conav::guidance
