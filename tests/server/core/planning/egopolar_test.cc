#include "server/core/planning/egopolar.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

namespace conav::planning {
namespace {

using geometry::Pose2;
constexpr double kPi = std::numbers::pi;

TEST(EgoPolarTest, TargetStraightAheadAlignedIsAllZeroAngles) {
  const EgoPolar e = egopolar({0, 0, 0}, {2, 0, 0});
  EXPECT_DOUBLE_EQ(e.r, 2.0);
  EXPECT_DOUBLE_EQ(e.phi, 0.0);
  EXPECT_DOUBLE_EQ(e.delta, 0.0);
}

TEST(EgoPolarTest, AnglesAreMeasuredFromTheLineOfSight) {
  // Target up-left: line of sight at 135 degrees.
  const EgoPolar e = egopolar({0, 0, 0}, {-1, 1, kPi / 2});
  EXPECT_NEAR(e.r, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(e.phi, kPi / 2 - 3 * kPi / 4, 1e-12);  // Target heading w.r.t. line of sight.
  EXPECT_NEAR(e.delta, -3 * kPi / 4, 1e-12);         // Robot heading w.r.t. line of sight.
}

TEST(ParkKuipersDistanceTest, MatchesEquationThreeOnHandComputedCases) {
  const MetricParams k;  // 1.2, 3.0 as in the seed.
  EXPECT_DOUBLE_EQ(park_kuipers_distance({0, 0, 0}, {1, 0, 0}, k), 1.0);
  // Target heading perpendicular to the line of sight: phi = pi/2, delta = 0.
  const double phi = kPi / 2;
  const double expected =
      std::sqrt(1.0 + std::pow(1.2 * phi, 2)) + 3.0 * std::abs(0.0 - std::atan(-1.2 * phi));
  EXPECT_NEAR(park_kuipers_distance({0, 0, 0}, {1, 0, kPi / 2}, k), expected, 1e-12);
  // Target to the left, robot looking along +x: phi = 0, delta = -pi/2.
  EXPECT_NEAR(park_kuipers_distance({0, 0, 0}, {0, 1, kPi / 2}, k), 1.0 + 3.0 * kPi / 2, 1e-12);
}

TEST(ParkKuipersDistanceTest, IsZeroOnlyForEqualPosesAndBoundedBelowByR) {
  const MetricParams k;
  EXPECT_DOUBLE_EQ(park_kuipers_distance({1, 2, 0.3}, {1, 2, 0.3}, k), 0.0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-5.0, 5.0), a(-kPi, kPi);
  for (int i = 0; i < 10000; ++i) {
    const Pose2 p{u(rng), u(rng), a(rng)}, q{u(rng), u(rng), a(rng)};
    const double d = park_kuipers_distance(p, q, k);
    ASSERT_GE(d, egopolar(p, q).r - 1e-12);
    ASSERT_GT(d, 0.0);
  }
}

TEST(ParkKuipersDistanceTest, IsAsymmetric) {
  const MetricParams k;
  const Pose2 a{0, 0, 0}, b{1, 1, kPi / 2};
  EXPECT_GT(std::abs(park_kuipers_distance(a, b, k) - park_kuipers_distance(b, a, k)), 0.1);
}

TEST(ParkKuipersDistanceTest, WeightsFollowTheConstants) {
  const Pose2 a{0, 0, 0}, b{1, 0, kPi / 2};
  const double base = park_kuipers_distance(a, b, {1.2, 3.0});
  EXPECT_GT(park_kuipers_distance(a, b, {1.2, 6.0}), base);
  EXPECT_GT(park_kuipers_distance(a, b, {2.4, 3.0}), base);
}

}  // namespace
}  // namespace conav::planning
