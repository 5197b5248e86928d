#include "server/core/guidance/qp2d.h"

#include <random>

#include <gtest/gtest.h>

namespace conav::guidance {
namespace {

/// Random constraints, all satisfied by `w` when `feasible`; some made contradictory otherwise.
std::vector<HalfPlane> random_constraints(std::mt19937& rng, int m, bool feasible) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), slack(0.0, 2.0), scale(0.01, 10.0);
  const Eigen::Vector2d w(3 * u(rng), 3 * u(rng));
  std::vector<HalfPlane> cs;
  for (int i = 0; i < m; ++i) {
    const Eigen::Vector2d a = scale(rng) * Eigen::Vector2d(u(rng), u(rng));
    cs.push_back({a, a.dot(w) - slack(rng) * a.norm()});
  }
  if (!feasible) {
    // a . u >= b and -a . u >= -b + 1 cannot both hold.
    const Eigen::Vector2d a(u(rng), u(rng));
    cs.push_back({a, 1.0});
    cs.push_back({-a, 0.5});
  }
  return cs;
}

void expect_kkt(const QpSolution& s, const Eigen::Vector2d& u0, const std::vector<HalfPlane>& cs) {
  ASSERT_EQ(s.status, QpStatus::kOptimal);
  ASSERT_LE(max_violation(s.u, cs), 1e-7);
  // Stationarity with non-negative multipliers on active constraints only.
  Eigen::Vector2d g = s.u - u0;
  for (int k = 0; k < s.num_active; ++k) {
    const HalfPlane& c = cs[s.active[k]];
    ASSERT_GE(s.multiplier[k], -1e-9);
    ASSERT_NEAR(c.a.dot(s.u), c.b, 1e-7 * (1.0 + std::abs(c.b)));  // Complementary slackness.
    g -= s.multiplier[k] * c.a;
  }
  ASSERT_LE(g.norm(), 1e-7 * (1.0 + (s.u - u0).norm()));
}

TEST(Qp2dTest, UnconstrainedOptimumWhenFeasible) {
  const std::vector<HalfPlane> cs{{{1, 0}, -5}, {{0, 1}, -5}};
  const QpSolution s = solve_qp2d({1, 2}, cs);
  EXPECT_EQ(s.status, QpStatus::kOptimal);
  EXPECT_EQ(s.u, Eigen::Vector2d(1, 2));
  EXPECT_EQ(s.num_active, 0);
}

TEST(Qp2dTest, ProjectsOntoOneAndOntoTwoConstraints) {
  const std::vector<HalfPlane> one{{{1, 0}, 1}};  // u_x >= 1.
  const QpSolution a = solve_qp2d({0, 3}, one);
  EXPECT_TRUE(a.u.isApprox(Eigen::Vector2d(1, 3)));
  EXPECT_EQ(a.num_active, 1);
  const std::vector<HalfPlane> two{{{1, 0}, 1}, {{0, 1}, 2}};  // The corner (1, 2).
  const QpSolution b = solve_qp2d({0, 0}, two);
  EXPECT_TRUE(b.u.isApprox(Eigen::Vector2d(1, 2)));
  EXPECT_EQ(b.num_active, 2);
}

TEST(Qp2dTest, ZeroNormalsAreTrivialOrInfeasible) {
  EXPECT_EQ(solve_qp2d({1, 1}, std::vector<HalfPlane>{{{0, 0}, -1}}).status, QpStatus::kOptimal);
  EXPECT_EQ(solve_qp2d({1, 1}, std::vector<HalfPlane>{{{0, 0}, 1}}).status, QpStatus::kInfeasible);
}

TEST(Qp2dTest, MatchesTheEnumerationOracleAndKktOnRandomFeasibleProblems) {
  std::mt19937 rng(2024);
  std::uniform_int_distribution<int> count(1, 100);
  std::uniform_real_distribution<double> u(-6.0, 6.0);
  for (int trial = 0; trial < 4000; ++trial) {
    const int m = trial < 3000 ? count(rng) % 12 + 1 : count(rng);  // Many small, some large.
    const auto cs = random_constraints(rng, m, true);
    const Eigen::Vector2d u0(u(rng), u(rng));
    const QpSolution s = solve_qp2d(u0, cs);
    const QpSolution oracle = solve_qp2d_by_enumeration(u0, cs);
    ASSERT_EQ(oracle.status, QpStatus::kOptimal) << "trial " << trial;
    expect_kkt(s, u0, cs);
    // The minimiser is unique (strictly convex objective).
    ASSERT_NEAR((s.u - oracle.u).norm(), 0.0, 1e-6 * (1.0 + oracle.u.norm()))
        << "trial " << trial << " m=" << m;
  }
}

TEST(Qp2dTest, ReportsInfeasibilityLikeTheOracle) {
  std::mt19937 rng(99);
  std::uniform_int_distribution<int> count(0, 60);
  std::uniform_real_distribution<double> u(-6.0, 6.0);
  for (int trial = 0; trial < 1000; ++trial) {
    const auto cs = random_constraints(rng, count(rng), false);
    const Eigen::Vector2d u0(u(rng), u(rng));
    ASSERT_EQ(solve_qp2d_by_enumeration(u0, cs).status, QpStatus::kInfeasible);
    const QpSolution s = solve_qp2d(u0, cs);
    ASSERT_EQ(s.status, QpStatus::kInfeasible) << "trial " << trial;
    ASSERT_TRUE(s.u.allFinite());
  }
}

}  // namespace
}  // namespace conav::guidance
