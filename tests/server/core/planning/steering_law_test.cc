#include "server/core/planning/steering_law.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "server/core/geometry/angle.h"

namespace conav::planning {
namespace {

using geometry::Pose2;
using geometry::wrap_angle;
constexpr double kPi = std::numbers::pi;

double gap(const Pose2& a, const Pose2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

TEST(SteeringLawTest, DrivesStraightToATargetAheadOnItsHeading) {
  const SteeringLaw law{SteeringParams{}};
  std::vector<Pose2> out;
  const SteerOutcome o = law.steer({0, 0, 0}, {3, 0, 0}, out);
  ASSERT_TRUE(o.reached);
  EXPECT_NEAR(o.length_m, 3.0, 0.051);
  for (const Pose2& p : out) {
    EXPECT_NEAR(p.y, 0.0, 1e-12);
    EXPECT_NEAR(p.theta, 0.0, 1e-12);
  }
  EXPECT_EQ(out.front(), (Pose2{0, 0, 0}));
  EXPECT_EQ(out.back(), (Pose2{3, 0, 0}));
}

TEST(SteeringLawTest, TurnsTowardATargetOnTheLeft) {
  const SteeringLaw law{SteeringParams{}};
  EXPECT_GT(law.curvature({0, 0, 0}, {3, 1, 0}), 0.0);
  EXPECT_LT(law.curvature({0, 0, 0}, {3, -1, 0}), 0.0);
  EXPECT_DOUBLE_EQ(law.curvature({1, 1, 0}, {1, 1, 0}), 0.0);
}

// The contract the planner relies on: from any pose at least 0.5 m from the target, the
// law arrives (position within tolerance_m, heading within heading_tolerance_rad) within
// max_length_factor x Dist, with bounded curvature and point spacing of at most step_m.
TEST(SteeringLawTest, ReachesTheTargetPoseFromManyRandomPoses) {
  const SteeringParams params;
  const SteeringLaw law{params};
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> range(0.5, 5.0), angle(-kPi, kPi);
  std::vector<Pose2> out;
  int reached = 0;
  const int trials = 3000;
  for (int i = 0; i < trials; ++i) {
    const double r = range(rng), bearing = angle(rng);
    const Pose2 from{1.0, -2.0, angle(rng)};
    const Pose2 to{from.x + r * std::cos(bearing), from.y + r * std::sin(bearing), angle(rng)};
    const SteerOutcome o = law.steer(from, to, out);
    if (!o.reached) continue;
    ++reached;
    ASSERT_LT(o.position_error_m, params.tolerance_m);
    ASSERT_LE(o.heading_error_rad, params.heading_tolerance_rad);
    ASSERT_EQ(out.front(), from);
    ASSERT_EQ(out.back(), to);
    // Every integrated step: bounded spacing, bounded turn, bounded curvature.
    for (std::size_t k = 1; k + 1 < out.size(); ++k) {
      const double s = gap(out[k - 1], out[k]);
      const double turn = std::abs(wrap_angle(out[k].theta - out[k - 1].theta));
      ASSERT_LE(s, params.step_m + 1e-12);
      ASSERT_LE(turn, params.max_turn_per_step_rad + 1e-9);
      // s is a chord, a hair shorter than its arc: allow for it.
      ASSERT_LE(turn, params.max_curvature_1pm * s * 1.001 + 1e-9);
    }
    ASSERT_LE(gap(out[out.size() - 2], out.back()), params.tolerance_m);
  }
  EXPECT_EQ(reached, trials);
}

TEST(SteeringLawTest, TrajectoryObeysUnicycleKinematics) {
  // Each chord points along the mean of its end headings (constant-curvature arcs).
  const SteeringLaw law{SteeringParams{}};
  std::vector<Pose2> out;
  ASSERT_TRUE(law.steer({0, 0, kPi / 2}, {2, -1, -kPi / 4}, out).reached);
  for (std::size_t k = 1; k + 1 < out.size(); ++k) {
    const double chord = std::atan2(out[k].y - out[k - 1].y, out[k].x - out[k - 1].x);
    const double mid = out[k - 1].theta + 0.5 * wrap_angle(out[k].theta - out[k - 1].theta);
    ASSERT_NEAR(wrap_angle(chord - mid), 0.0, 1e-9) << "step " << k;
  }
}

TEST(SteeringLawTest, GivesUpPastTheLengthLimit) {
  SteeringParams p;
  p.max_curvature_1pm = 0.5;  // Turns of radius 2 m: a target 0.3 m behind is out of reach.
  const SteeringLaw law{p};
  std::vector<Pose2> out;
  const SteerOutcome o = law.steer({0, 0, 0}, {-0.3, 0, kPi}, out);
  EXPECT_FALSE(o.reached);
  EXPECT_GT(o.position_error_m, 0.0);
  EXPECT_LE(
      o.length_m,
      p.max_length_factor * park_kuipers_distance({0, 0, 0}, {-0.3, 0, kPi}, p.metric) + p.step_m);
}

TEST(SteeringLawTest, SpeedFallsWithCurvature) {
  const SteeringLaw law{SteeringParams{}};
  const UnicycleCommand straight = law.command({0, 0, 0}, {3, 0, 0}, 1.0);
  EXPECT_DOUBLE_EQ(straight.speed_mps, 1.0);
  EXPECT_DOUBLE_EQ(straight.yaw_rate_radps, 0.0);
  const UnicycleCommand turn = law.command({0, 0, 0}, {1, 1, kPi / 2}, 1.0);
  EXPECT_LT(turn.speed_mps, 1.0);
  EXPECT_GT(turn.yaw_rate_radps, 0.0);
  const double kappa = law.curvature({0, 0, 0}, {1, 1, kPi / 2});
  EXPECT_NEAR(turn.speed_mps, 1.0 / (1.0 + 0.4 * kappa * kappa), 1e-12);
  EXPECT_NEAR(turn.yaw_rate_radps, kappa * turn.speed_mps, 1e-12);
}

TEST(SteeringLawTest, RejectsParametersOutOfRange) {
  const auto bad = [](auto mutate) {
    SteeringParams p;
    mutate(p);
    return p;
  };
  EXPECT_THROW(SteeringLaw(bad([](SteeringParams& p) { p.metric.k_phi = 0; })),
               std::invalid_argument);
  EXPECT_THROW(SteeringLaw(bad([](SteeringParams& p) { p.metric.k_delta = NAN; })),
               std::invalid_argument);
  EXPECT_THROW(SteeringLaw(bad([](SteeringParams& p) { p.step_m = 0; })), std::invalid_argument);
  EXPECT_THROW(SteeringLaw(bad([](SteeringParams& p) { p.tolerance_m = -1; })),
               std::invalid_argument);
  EXPECT_THROW(SteeringLaw(bad([](SteeringParams& p) { p.heading_tolerance_rad = 4; })),
               std::invalid_argument);
  EXPECT_THROW(SteeringLaw(bad([](SteeringParams& p) { p.max_turn_per_step_rad = 0; })),
               std::invalid_argument);
  EXPECT_THROW(SteeringLaw(bad([](SteeringParams& p) { p.max_curvature_1pm = INFINITY; })),
               std::invalid_argument);
  EXPECT_THROW(SteeringLaw(bad([](SteeringParams& p) { p.max_length_factor = 1.0; })),
               std::invalid_argument);
  EXPECT_THROW(SteeringLaw(bad([](SteeringParams& p) { p.beta = -1; })), std::invalid_argument);
  EXPECT_THROW(SteeringLaw(bad([](SteeringParams& p) { p.lambda = 0; })), std::invalid_argument);
}

}  // namespace
}  // namespace conav::planning
