#include "server/core/sim/unicycle.h"

#include <cmath>

#include <gtest/gtest.h>

#include "server/core/sim/stylus_pilot.h"

namespace conav::sim {
namespace {

TEST(UnicycleTest, SpeedAndTurnRateFollowTheCommandWithinTheLimits) {
  const UnicycleParams p;  // 1 m/s, 2 rad/s, 1 m/s^2, 4 rad/s^2.
  UnicycleState s;
  const double dt = 0.01;
  step_unicycle(s, 5.0, -9.0, p, dt);  // Beyond every limit.
  EXPECT_NEAR(s.speed_mps, p.max_accel_mps2 * dt, 1e-12);
  EXPECT_NEAR(s.yaw_rate_radps, -p.max_yaw_accel_radps2 * dt, 1e-12);
  for (int k = 0; k < 300; ++k) step_unicycle(s, 5.0, -9.0, p, dt);
  EXPECT_DOUBLE_EQ(s.speed_mps, p.max_speed_mps);
  EXPECT_DOUBLE_EQ(s.yaw_rate_radps, -p.max_yaw_rate_radps);
  // Braking from full speed takes v / a.
  int steps = 0;
  while (s.speed_mps > 0.0 && steps < 1000) {
    step_unicycle(s, 0.0, 0.0, p, dt);
    ++steps;
  }
  EXPECT_NEAR(steps * dt, p.max_speed_mps / p.max_accel_mps2, 2 * dt);
  // Nonsense commands stop it like zero.
  s.speed_mps = 0.5;
  step_unicycle(s, NAN, 0.0, p, dt);
  EXPECT_NEAR(s.speed_mps, 0.5 - p.max_accel_mps2 * dt, 1e-12);
}

TEST(UnicycleTest, ItMovesOnlyAlongItsHeading) {
  UnicycleState s;
  s.pose = {1.0, 2.0, M_PI / 2};
  for (int k = 0; k < 200; ++k) step_unicycle(s, 0.5, 0.0, UnicycleParams{}, 0.01);
  EXPECT_NEAR(s.pose.x, 1.0, 1e-12);
  EXPECT_GT(s.pose.y, 2.5);
  EXPECT_THROW(validate(UnicycleParams{.max_accel_mps2 = 0.0}), std::invalid_argument);
  EXPECT_EQ(parse_robot_kind("unicycle"), RobotKind::kUnicycle);
  EXPECT_THROW(parse_robot_kind("tank"), std::invalid_argument);
}

TEST(StylusPilotTest, TheAdversarialHandSteersAtTheNearestObstacleAtFullDeflection) {
  guidance::GuidanceParams gp;
  StylusPilot pilot(PilotKind::kAdversarial, gp, 1.2, stylus::StylusHand{},
                    stylus::StylusMapping{});
  UnicycleState robot;  // At the origin facing +x; the obstacle is to its left.
  const std::vector<guidance::MovingCircle> obstacles{{{0.0, 3.0}, 0.5, Eigen::Vector2d::Zero()},
                                                      {{0.0, -6.0}, 0.5, Eigen::Vector2d::Zero()}};
  for (int k = 0; k < 100; ++k) pilot.update({}, {}, robot, obstacles, {}, 0.01);
  EXPECT_GT(pilot.command().speed_mps, 0.8);
  EXPECT_GT(pilot.command().yaw_rate_radps, 1.0) << "turning left, at the nearer one";
}

}  // namespace
}  // namespace conav::sim
