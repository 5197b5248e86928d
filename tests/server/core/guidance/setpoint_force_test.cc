#include "server/core/guidance/setpoint_force.h"

#include <cmath>

#include <gtest/gtest.h>

#include "server/core/common/windowed_min.h"

namespace conav::guidance {
namespace {

ForceSetpoint setpoint() {
  ForceSetpoint s;
  s.u_target_mps = {0.4, 0.3};
  s.heading_rad = 0.5;
  s.k_f = 10.0;
  return s;
}

TEST(SetpointForceTest, TheSpringPullsTowardTheSetpointAlongTheSpeedAxis) {
  const ForceSetpoint s = setpoint();
  const Eigen::Vector2d u = unicycle_u_ref(0.6, s.heading_rad);
  const SetpointForce f = force_at(s, u);
  EXPECT_NEAR((f.force_n - 10.0 * (s.u_target_mps - u)).norm(), 0.0, 1e-12);
  EXPECT_EQ(f.force_n, f.raw_force_n);
  const HapticForce split = split_force(f.force_n, s.heading_rad, 1.0, 1.0);
  EXPECT_EQ(f.haptic.linear_n, split.linear_n);
  EXPECT_EQ(f.haptic.angular_n, split.angular_n);
  // Faster than the set-point along the heading: F_v pushes back, and more so the faster.
  const SetpointForce faster = force_at(s, unicycle_u_ref(0.9, s.heading_rad));
  EXPECT_LT(faster.haptic.linear_n, f.haptic.linear_n);
}

TEST(SetpointForceTest, LineEightAndNoForceGiveZero) {
  ForceSetpoint s = setpoint();
  const SetpointForce still = force_at(s, Eigen::Vector2d::Zero());
  EXPECT_TRUE(still.zero_command);
  EXPECT_EQ(still.force_n, Eigen::Vector2d::Zero());
  EXPECT_NE(still.raw_force_n, Eigen::Vector2d::Zero()) << "raw force is k_f (u_cbf - 0)";
  EXPECT_EQ(still.haptic.angular_n, 0.0);
  s.no_force = true;
  const SetpointForce none = force_at(s, unicycle_u_ref(0.5, 0.0));
  EXPECT_EQ(none.force_n, Eigen::Vector2d::Zero());
  EXPECT_EQ(none.haptic.linear_n, 0.0);
}

TEST(SetpointForceTest, TheTowardSafeVelocityCueTurnsByTheSetpointsBearing) {
  ForceSetpoint s = setpoint();
  s.turn_toward_safe_velocity = true;
  s.k_omega = 2.0;
  const SetpointForce f = force_at(s, unicycle_u_ref(0.3, s.heading_rad));
  const double bearing = std::atan2(0.3, 0.4) - 0.5;
  EXPECT_NEAR(f.haptic.angular_n, 2.0 * bearing, 1e-12);
}

TEST(WindowedMinTest, KeepsTheSmallestOfTheLastOneToTwoWindows) {
  WindowedMin<int> m(10.0);
  EXPECT_FALSE(m.best());
  m.add(0.0, 1, 5.0);
  m.add(1.0, 2, 3.0);
  m.add(2.0, 3, 4.0);
  EXPECT_EQ(*m.best(), 2);
  m.add(11.0, 4, 6.0);  // A new bucket: the old one is still remembered.
  EXPECT_EQ(*m.best(), 2);
  m.add(22.0, 5, 7.0);  // Two windows on: the key-3 bucket is forgotten.
  EXPECT_EQ(*m.best(), 4);
  m.add(60.0, 6, 9.0);  // After a long gap nothing old survives.
  EXPECT_EQ(*m.best(), 6);
  m.reset();
  EXPECT_FALSE(m.best());
}

}  // namespace
}  // namespace conav::guidance
