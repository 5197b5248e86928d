#include "server/core/guidance/haptic_split.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace conav::guidance {
namespace {

constexpr double kPi = std::numbers::pi;

// Robot heading pi/2 (north): forward is +y, left is -x.
HapticForce split_north(double forward, double left) {
  return split_force(Eigen::Vector2d(-left, forward), kPi / 2, 2.0, 3.0);
}

TEST(HapticSplitTest, SignsInAllFourQuadrants) {
  const HapticForce fl = split_north(1, 1);    // Ahead and left.
  const HapticForce fr = split_north(1, -1);   // Ahead and right.
  const HapticForce bl = split_north(-1, 1);   // Behind and left.
  const HapticForce br = split_north(-1, -1);  // Behind and right.
  EXPECT_GT(fl.linear_n, 0);
  EXPECT_GT(fl.angular_n, 0);
  EXPECT_GT(fr.linear_n, 0);
  EXPECT_LT(fr.angular_n, 0);
  // Behind the robot the turn flips, as the seed's atan of the ratio says.
  EXPECT_LT(bl.linear_n, 0);
  EXPECT_LT(bl.angular_n, 0);
  EXPECT_LT(br.linear_n, 0);
  EXPECT_GT(br.angular_n, 0);
  EXPECT_NEAR(fl.linear_n, 2.0, 1e-12);             // k_v * 1.
  EXPECT_NEAR(fl.angular_n, 3.0 * kPi / 4, 1e-12);  // k_omega * atan(1).
}

TEST(HapticSplitTest, GuardsThePureSidewaysAndZeroForces) {
  // Heading 0, so the longitudinal component is exactly zero (at pi/2 rounding makes it
  // +-1e-16, and the seed's formula is discontinuous there by design).
  const HapticForce left = split_force(Eigen::Vector2d(0, 2), 0.0, 2.0, 3.0);
  EXPECT_EQ(left.linear_n, 0.0);
  EXPECT_NEAR(left.angular_n, 3.0 * kPi / 2, 1e-12);
  const HapticForce right = split_force(Eigen::Vector2d(0, -2), 0.0, 2.0, 3.0);
  EXPECT_EQ(right.linear_n, 0.0);
  EXPECT_NEAR(right.angular_n, -3.0 * kPi / 2, 1e-12);
  const HapticForce none = split_force(Eigen::Vector2d::Zero(), 1.0, 2.0, 3.0);
  EXPECT_EQ(none.linear_n, 0.0);
  EXPECT_EQ(none.angular_n, 0.0);
  EXPECT_TRUE(std::isfinite(split_force(Eigen::Vector2d(1e-300, 1.0), 0.0, 1, 1).angular_n));
}

}  // namespace
}  // namespace conav::guidance
