#pragma once

#include <array>
#include <cstdint>
#include <span>

#include <Eigen/Core>

namespace conav::guidance {

/// A linear constraint a . u >= b on a planar velocity u.
struct HalfPlane {
  Eigen::Vector2d a = Eigen::Vector2d::Zero();
  double b = 0.0;
};

enum class QpStatus : std::uint8_t {
  kOptimal,     ///< u is the exact minimiser.
  kInfeasible,  ///< No u satisfies every constraint; u is left at the last iterate.
};

/// The answer to a 2-D projection QP.
struct QpSolution {
  Eigen::Vector2d u = Eigen::Vector2d::Zero();
  QpStatus status = QpStatus::kOptimal;
  /// Indices of the active constraints at the optimum (at most two in the plane), and their
  /// multipliers: u = u0 + sum(lambda_i a_i), lambda_i >= 0 (the KKT conditions).
  std::uint8_t num_active = 0;
  std::array<std::uint32_t, 2> active{};
  std::array<double, 2> multiplier{};
};

/// Solves min 1/2 |u - u0|^2 s.t. a_i . u >= b_i exactly, with the dual active-set method of
/// Goldfarb & Idnani (1983) specialised to the plane: start at the unconstrained optimum u0,
/// add the most violated constraint, step in the primal and dual until it is active, dropping
/// constraints whose multiplier reaches zero. Finite; O(m) per iteration, a handful of
/// iterations in practice. Allocates nothing. Constraints with a = 0 are satisfied when
/// b <= 0 and make the problem infeasible otherwise.
QpSolution solve_qp2d(const Eigen::Vector2d& u0, std::span<const HalfPlane> constraints);

/// The same problem by enumeration: the optimum is u0, or the projection of u0 on one
/// constraint's line, or the intersection of two lines; the feasible candidate closest to u0
/// wins. O(m^3): a test oracle and a benchmark baseline, not for the guidance loop.
QpSolution solve_qp2d_by_enumeration(const Eigen::Vector2d& u0,
                                     std::span<const HalfPlane> constraints);

/// Largest violation max(0, b_i - a_i . u) over the constraints (0 when u is feasible).
double max_violation(const Eigen::Vector2d& u, std::span<const HalfPlane> constraints);

}  // namespace conav::guidance
