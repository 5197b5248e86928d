#include "server/session/force_limit.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "server/core/planning/plan_tree.h"
#include "server/session/session.h"

namespace conav::session {
namespace {

TEST(ForceLimitTest, ScalesEachForceToTheLimitAndZeroesAnythingNonFinite) {
  guidance::GuidanceOutput o;
  o.force_n = {30, 40};  // 50 N.
  o.raw_force_n = {3, 4};
  o.haptic = {-60, 0.5};
  ForceBound b = bound_force(o, 25);
  EXPECT_TRUE(b.limited);
  EXPECT_FALSE(b.invalid);
  EXPECT_NEAR(o.force_n.norm(), 25, 1e-12);
  EXPECT_NEAR(o.force_n.x() / o.force_n.y(), 0.75, 1e-12) << "the direction is kept";
  EXPECT_EQ(o.raw_force_n, Eigen::Vector2d(3, 4));
  EXPECT_EQ(o.haptic.linear_n, -25);
  EXPECT_EQ(o.haptic.angular_n, 0.5);
  o.u_cbf_mps.x() = NAN;
  b = bound_force(o, 25);
  EXPECT_TRUE(b.invalid);
  EXPECT_EQ(o.force_n, Eigen::Vector2d::Zero());
  EXPECT_EQ(o.haptic.linear_n, 0);
  EXPECT_TRUE(o.u_cbf_mps.allFinite());
}

// A property: whatever parameters a session may have (within the override ranges) and
// whatever state and command reach it, a reply's force is finite and within the limit.
TEST(ForceLimitTest, NoSessionEverRepliesWithANonFiniteOrTooLargeForce) {
  planning::silence_planner_info_logs();
  const geometry::Scenario scenario = geometry::builtin_scenario("default");
  planning::PlannerParams pp;
  pp.max_nodes = 400;
  auto outcome = std::make_shared<TreeOutcome>();
  outcome->tree = planning::plan_tree(scenario, pp).tree;
  outcome->solved = true;
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ManualClock clock;
  for (int trial = 0; trial < 200; ++trial) {
    Session::Settings s;
    s.planner = pp;
    s.guidance.k_f = 100.0 * (1.0 - u(rng));  // (0, 100]
    s.guidance.cbf.max_speed_mps = 5.0 * (1.0 - u(rng));
    s.guidance.d_max_m = 10.0 * (1.0 - u(rng));
    s.guidance.cbf.q = 100.0 * (1.0 - u(rng));
    s.guidance.cbf.d_safe_m2 = 25.0 * u(rng);
    s.guidance.turn_toward_safe_velocity = u(rng) < 0.5;
    s.guidance.k_omega = 1.0 + 1e6 * u(rng);  // The config may set any positive gain.
    Session session("s", "t", "w", "open", "default", scenario, s, clock);
    session.on_tree(outcome, false);
    for (int k = 0; k < 50; ++k) {
      session.drive({{-2.0 + 14.0 * u(rng), -2.0 + 14.0 * u(rng), 8.0 * u(rng) - 4.0}, 0, 0});
      PilotInput in;
      in.planar = u(rng) < 0.5;
      in.velocity_mps = {20.0 * u(rng) - 10.0, 20.0 * u(rng) - 10.0};
      in.speed_mps = 20.0 * u(rng) - 10.0;
      const PilotResult r = session.guide(in);
      ASSERT_FALSE(r.planning);
      const guidance::GuidanceOutput& o = r.out;
      ASSERT_TRUE(o.force_n.allFinite() && o.raw_force_n.allFinite());
      ASSERT_TRUE(std::isfinite(o.haptic.linear_n) && std::isfinite(o.haptic.angular_n));
      ASSERT_LE(o.force_n.norm(), s.guidance.max_force_n + 1e-9);
      ASSERT_LE(o.raw_force_n.norm(), s.guidance.max_force_n + 1e-9);
      ASSERT_LE(std::abs(o.haptic.linear_n), s.guidance.max_force_n);
      ASSERT_LE(std::abs(o.haptic.angular_n), s.guidance.max_force_n);
    }
  }
}

}  // namespace
}  // namespace conav::session
