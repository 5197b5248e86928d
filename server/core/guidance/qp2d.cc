#include "server/core/guidance/qp2d.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace conav::guidance {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Feasibility tolerance, relative to |a| (constraints are scaled by obstacle distances).
constexpr double kTol = 1e-9;

double slack(const HalfPlane& c, const Eigen::Vector2d& u) { return c.a.dot(u) - c.b; }

/// Solves [c0 c1] r = rhs by Cramer's rule; the caller guarantees c0, c1 independent.
Eigen::Vector2d solve_columns(const Eigen::Vector2d& c0, const Eigen::Vector2d& c1,
                              const Eigen::Vector2d& rhs) {
  const double det = c0.x() * c1.y() - c1.x() * c0.y();
  return {(rhs.x() * c1.y() - c1.x() * rhs.y()) / det, (c0.x() * rhs.y() - rhs.x() * c0.y()) / det};
}

bool satisfied(const HalfPlane& c, const Eigen::Vector2d& u) {
  return slack(c, u) >= -kTol * (1.0 + c.a.norm() + std::abs(c.b));
}

}  // namespace

double max_violation(const Eigen::Vector2d& u, std::span<const HalfPlane> constraints) {
  double worst = 0.0;
  for (const HalfPlane& c : constraints) worst = std::max(worst, -slack(c, u));
  return worst;
}

QpSolution solve_qp2d(const Eigen::Vector2d& u0, std::span<const HalfPlane> constraints) {
  QpSolution s;
  s.u = u0;
  for (const HalfPlane& c : constraints) {
    if (c.a.squaredNorm() == 0.0 && c.b > kTol) {
      s.status = QpStatus::kInfeasible;
      return s;
    }
  }
  // Each outer round makes one more constraint active for good or proves infeasibility; G-I
  // never revisits an active set, so this bound is generous.
  const std::size_t max_rounds = 4 * constraints.size() + 8;
  for (std::size_t round = 0; round < max_rounds; ++round) {
    // The most violated constraint, by distance to its line.
    std::uint32_t p = 0;
    double worst = 0.0;
    bool found = false;
    for (std::uint32_t i = 0; i < constraints.size(); ++i) {
      const HalfPlane& c = constraints[i];
      const double n = c.a.norm();
      if (n == 0.0 || satisfied(c, s.u)) continue;
      const double d = -slack(c, s.u) / n;
      if (!found || d > worst) {
        p = i;
        worst = d;
        found = true;
      }
    }
    if (!found) return s;

    const Eigen::Vector2d& ap = constraints[p].a;
    double lambda_p = 0.0;
    for (;;) {
      // Primal direction z: a_p projected off the active normals; dual direction r: the
      // active normals' share of a_p (a_p = z + sum r_j n_j).
      Eigen::Vector2d z = ap;
      std::array<double, 2> r{0.0, 0.0};
      if (s.num_active == 1) {
        const Eigen::Vector2d& n1 = constraints[s.active[0]].a;
        r[0] = n1.dot(ap) / n1.squaredNorm();
        z = ap - r[0] * n1;
      } else if (s.num_active == 2) {
        // Two active constraints were added with independent normals (z != 0 on adding).
        const Eigen::Vector2d rr =
            solve_columns(constraints[s.active[0]].a, constraints[s.active[1]].a, ap);
        r = {rr[0], rr[1]};
        z.setZero();
      }
      const double zz = z.squaredNorm();
      const bool has_primal_step = zz > 1e-18 * ap.squaredNorm();
      const double t_full = has_primal_step ? -slack(constraints[p], s.u) / z.dot(ap) : kInf;
      double t_partial = kInf;
      int blocking = -1;
      for (int j = 0; j < s.num_active; ++j) {
        if (r[j] > 0.0 && s.multiplier[j] / r[j] < t_partial) {
          t_partial = s.multiplier[j] / r[j];
          blocking = j;
        }
      }
      const double t = std::min(t_full, t_partial);
      if (t == kInf) {
        s.status = QpStatus::kInfeasible;  // a_p is a non-positive mix of active normals.
        return s;
      }
      if (has_primal_step) s.u += t * z;
      for (int j = 0; j < s.num_active; ++j) s.multiplier[j] -= t * r[j];
      lambda_p += t;
      if (t == t_full) {
        s.active[s.num_active] = p;
        s.multiplier[s.num_active] = lambda_p;
        ++s.num_active;
        break;
      }
      // Partial step: the blocking constraint's multiplier reached zero; drop it, retry p.
      if (blocking == 0 && s.num_active == 2) {
        s.active[0] = s.active[1];
        s.multiplier[0] = s.multiplier[1];
      }
      --s.num_active;
    }
  }
  s.status = QpStatus::kInfeasible;  // Unreachable for a correct G-I; fail safe, not open.
  return s;
}

QpSolution solve_qp2d_by_enumeration(const Eigen::Vector2d& u0,
                                     std::span<const HalfPlane> constraints) {
  QpSolution best;
  best.status = QpStatus::kInfeasible;
  double best_d = kInf;
  const auto consider = [&](const Eigen::Vector2d& u) {
    for (const HalfPlane& c : constraints) {
      if (!satisfied(c, u)) return;
    }
    const double d = (u - u0).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best.u = u;
      best.status = QpStatus::kOptimal;
    }
  };
  consider(u0);
  for (std::size_t i = 0; i < constraints.size(); ++i) {
    const HalfPlane& c = constraints[i];
    if (c.a.squaredNorm() == 0.0) continue;
    consider(u0 - (slack(c, u0) / c.a.squaredNorm()) * c.a);
    for (std::size_t j = i + 1; j < constraints.size(); ++j) {
      // The point on both lines: rows a_i, a_j; solved as columns of the transpose.
      const Eigen::Vector2d& aj = constraints[j].a;
      const double det = c.a.x() * aj.y() - c.a.y() * aj.x();
      if (std::abs(det) < 1e-12 * (1.0 + c.a.squaredNorm() + aj.squaredNorm())) continue;
      consider(solve_columns(Eigen::Vector2d(c.a.x(), aj.x()), Eigen::Vector2d(c.a.y(), aj.y()),
                             Eigen::Vector2d(c.b, constraints[j].b)));
    }
  }
  return best;
}

}  // namespace conav::guidance
