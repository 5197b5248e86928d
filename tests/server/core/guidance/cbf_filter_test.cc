#include "server/core/guidance/cbf_filter.h"

#include <random>

#include <gtest/gtest.h>

namespace conav::guidance {
namespace {

CbfParams params(double max_speed = 1.0) {
  CbfParams p;
  p.q = 2.0;
  p.d_safe_m2 = 0.3;
  p.max_speed_mps = max_speed;
  return p;
}

TEST(CbfFilterTest, PassesASafeCommandThrough) {
  CbfFilter f(params());
  const std::vector<MovingCircle> obs{{{5, 0}, 0.5, {0, 0}}};
  const CbfResult r = f.filter({0, 0}, {0.5, 0.2}, obs);
  EXPECT_EQ(r.outcome, CbfOutcome::kSolved);
  EXPECT_TRUE(r.u.isApprox(Eigen::Vector2d(0.5, 0.2)));
  EXPECT_EQ(r.num_active, 0);
  EXPECT_NEAR(r.min_barrier, 25.0 - 0.25 - 0.3, 1e-12);
}

TEST(CbfFilterTest, EnforcesTheSpeedLimitPolygon) {
  CbfFilter f(params(1.0));
  const CbfResult r = f.filter({0, 0}, {3, 4}, {});
  EXPECT_EQ(r.outcome, CbfOutcome::kSolved);
  EXPECT_LE(r.u.norm(), 1.0 + 1e-9);
  EXPECT_GE(r.u.norm(), std::cos(M_PI / 16) - 1e-9);
  EXPECT_EQ(r.active[0], kSpeedLimitConstraint);
}

// Drive straight at an obstacle through the filter: the barrier never goes negative and
// the robot stops short of the safe ring, deflected if it can.
TEST(CbfFilterTest, KeepsBarrierNonNegativeNearObstacle) {
  CbfFilter f(params());
  const std::vector<MovingCircle> obs{{{3, 0.05}, 0.5, {0, 0}}};
  Eigen::Vector2d x(0, 0);
  const double dt = 0.01;
  double min_h = 1e9;
  for (int k = 0; k < 1500; ++k) {
    const CbfResult r = f.filter(x, Eigen::Vector2d(1, 0), obs);
    ASSERT_EQ(r.outcome, CbfOutcome::kSolved);
    x += dt * r.u;
    min_h = std::min(min_h, f.barrier(x, obs[0]));
  }
  EXPECT_GE(min_h, -1e-3);  // Euler steps of 1 cm: h can dip by O(dt^2) only.
  EXPECT_GT(x.x(), 3.0);    // It slid round the obstacle and went on.
}

TEST(CbfFilterTest, ObstacleVelocityTermHoldsTheBarrierAgainstAnApproachingObstacle) {
  // An obstacle runs at the robot at 0.6 m/s; the robot's nominal command is to stay put.
  for (bool use_velocity : {false, true}) {
    CbfParams p = params(1.0);
    p.use_obstacle_velocity = use_velocity;
    CbfFilter f(p);
    Eigen::Vector2d x(0, 0);
    MovingCircle o{{3, 0.2}, 0.5, {-0.6, 0}};
    double min_h = 1e9;
    for (int k = 0; k < 800; ++k) {
      std::vector<MovingCircle> obs{o};
      const CbfResult r = f.filter(x, Eigen::Vector2d::Zero(), obs);
      x += 0.01 * r.u;
      o.center += 0.01 * o.velocity_mps;
      min_h = std::min(min_h, f.barrier(x, o));
    }
    if (use_velocity) {
      EXPECT_GE(min_h, -1e-2);
    } else {
      EXPECT_LT(min_h, -0.1);  // The seed's static form lets a moving obstacle in.
    }
  }
}

TEST(CbfFilterTest, FallsBackWhenInfeasible) {
  CbfParams p = params(0.1);
  p.q = 10.0;
  CbfFilter f(p);
  // Deep inside the safe ring: escaping at rate q h needs far more than 0.1 m/s.
  const std::vector<MovingCircle> inside{{{0.6, 0}, 0.5, {0, 0}}};
  const CbfResult a = f.filter({0, 0}, {0, 0}, inside);
  EXPECT_EQ(a.outcome, CbfOutcome::kSpeedLimitDropped);
  EXPECT_LT(a.u.x(), 0.0);  // Away from the obstacle.
  // Squeezed between two: no direction satisfies both.
  const std::vector<MovingCircle> squeezed{{{0.6, 0}, 0.5, {0, 0}}, {{-0.6, 0}, 0.5, {0, 0}}};
  const CbfResult b = f.filter({0, 0}, {0.3, 0}, squeezed);
  EXPECT_EQ(b.outcome, CbfOutcome::kStopped);
  EXPECT_EQ(b.u, Eigen::Vector2d::Zero());
}

TEST(CbfFilterTest, NeverReturnsNaNOnRandomScenes) {
  CbfFilter f(params());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-3.0, 3.0), r(0.1, 1.0);
  std::vector<MovingCircle> obs;
  for (int trial = 0; trial < 2000; ++trial) {
    obs.clear();
    for (int i = 0; i < 1 + trial % 30; ++i)
      obs.push_back({{u(rng), u(rng)}, r(rng), {u(rng), u(rng)}});
    const CbfResult res = f.filter({u(rng), u(rng)}, {u(rng), u(rng)}, obs);
    ASSERT_TRUE(res.u.allFinite());
    if (res.outcome != CbfOutcome::kStopped) {
      ASSERT_LE(res.num_active, 2);
    }
  }
}

TEST(CbfFilterTest, RejectsBadParams) {
  CbfParams p;
  p.q = 0;
  EXPECT_THROW(CbfFilter{p}, std::invalid_argument);
  p = CbfParams{};
  p.d_safe_m2 = -1;
  EXPECT_THROW(CbfFilter{p}, std::invalid_argument);
  p = CbfParams{};
  p.speed_polygon_sides = 3;
  EXPECT_THROW(CbfFilter{p}, std::invalid_argument);
  p = CbfParams{};
  p.max_speed_mps = NAN;
  EXPECT_THROW(CbfFilter{p}, std::invalid_argument);
}

}  // namespace
}  // namespace conav::guidance
