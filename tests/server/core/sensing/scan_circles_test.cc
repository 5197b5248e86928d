#include "server/core/sensing/scan_circles.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "server/core/sensing/obstacle_tracker.h"
#include "server/core/sensing/scan_simulator.h"

namespace conav::sensing {
namespace {

const geometry::Bounds kRoom{0.0, 0.0, 10.0, 10.0};

TEST(ScanCirclesTest, FindsEachRoundObstacleWhereItIsAndNotTheWalls) {
  std::mt19937_64 rng(5);
  const std::vector<geometry::Circle> world{
      {{5.0, 5.0}, 0.5}, {{2.0, 8.0}, 0.3}, {{7.5, 2.0}, 0.4}};
  for (const geometry::Pose2 laser :
       {geometry::Pose2{2.0, 3.0, 0.0}, geometry::Pose2{8.0, 7.0, 2.0}}) {
    const LaserScan scan = simulate_scan(world, kRoom, laser, LaserModel{}, rng);
    const std::vector<geometry::Circle> found = scan_circles(scan, laser, ScanCircleParams{});
    ASSERT_EQ(found.size(), world.size()) << "every obstacle, and no wall";
    for (const geometry::Circle& w : world) {
      double best = INFINITY;
      const geometry::Circle* match = nullptr;
      for (const geometry::Circle& f : found) {
        if ((f.center - w.center).norm() < best) {
          best = (f.center - w.center).norm();
          match = &f;
        }
      }
      ASSERT_NE(match, nullptr);
      EXPECT_LT(best, 0.05) << "the fit finds the centre behind the arc";
      EXPECT_NEAR(match->radius_m, w.radius_m, 0.05);
    }
  }
}

TEST(ScanCirclesTest, AnEmptyRoomsWallsAndCornersAreNoObstacle) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.5, 9.5), a(-3.0, 3.0);
  for (int i = 0; i < 200; ++i) {
    const geometry::Pose2 laser{u(rng), u(rng), a(rng)};
    EXPECT_TRUE(
        scan_circles(simulate_scan({}, kRoom, laser, LaserModel{}, rng), laser, ScanCircleParams{})
            .empty())
        << "from (" << laser.x << ", " << laser.y << ")";
  }
}

TEST(ScanCirclesTest, NoReturnsNoiseAndNonsenseGiveNothing) {
  LaserScan scan;
  scan.angle_min_rad = -std::numbers::pi;
  scan.angle_increment_rad = 2 * std::numbers::pi / 360;
  scan.range_min_m = 0.1;
  scan.range_max_m = 12.0;
  scan.ranges_m.assign(360, std::numeric_limits<float>::infinity());
  scan.ranges_m[10] = NAN;
  scan.ranges_m[11] = 3.0f;   // One lone return: fewer than min_points.
  scan.ranges_m[12] = 0.05f;  // Below range_min.
  const geometry::Pose2 at{5.0, 5.0, 0.0};
  EXPECT_TRUE(scan_circles(scan, at, ScanCircleParams{}).empty());
  EXPECT_TRUE(scan_circles(scan, geometry::Pose2{NAN, 0, 0}, ScanCircleParams{}).empty());
  EXPECT_THROW(validate(ScanCircleParams{.min_points = 1}), std::invalid_argument);
}

TEST(ScanCirclesTest, AnObstacleAcrossTheScansSeamIsOneCircle) {
  std::mt19937_64 rng(9);
  // Straight behind the laser, where the scan starts and ends (angle -pi = pi).
  const std::vector<geometry::Circle> world{{{3.0, 5.0}, 0.4}};
  const geometry::Pose2 laser{5.0, 5.0, 0.0};
  const std::vector<geometry::Circle> found = scan_circles(
      simulate_scan(world, kRoom, laser, LaserModel{}, rng), laser, ScanCircleParams{});
  ASSERT_EQ(found.size(), 1u);
  EXPECT_LT((found[0].center - world[0].center).norm(), 0.05);
}

TEST(ObstacleTrackerTest, AMovingObstacleKeepsItsIdAndGetsItsVelocity) {
  std::mt19937_64 rng(3);
  ObstacleTracker tracker;
  const geometry::Pose2 laser{2.0, 2.0, 0.0};
  std::vector<std::pair<std::uint32_t, guidance::MovingCircle>> tracked;
  std::uint32_t id = 0;
  for (int k = 0; k < 20; ++k) {
    const double t = 0.1 * k;
    const std::vector<geometry::Circle> world{{{4.0 + 0.5 * t, 6.0}, 0.4}, {{8.0, 3.0}, 0.3}};
    tracked = tracker.update(scan_circles(simulate_scan(world, kRoom, laser, LaserModel{}, rng),
                                          laser, ScanCircleParams{}),
                             t);
    ASSERT_EQ(tracked.size(), 2u);
    for (const auto& [i, c] : tracked) {
      if (std::abs(c.center.y() - 6.0) > 0.2) continue;
      if (k == 0) id = i;
      EXPECT_EQ(i, id) << "the same track all along";
    }
  }
  for (const auto& [i, c] : tracked) {
    const Eigen::Vector2d expect = i == id ? Eigen::Vector2d(0.5, 0.0) : Eigen::Vector2d::Zero();
    EXPECT_LT((c.velocity_mps - expect).norm(), 0.1) << "track " << i;
  }
  // Something new, far from every track: a new id.
  const auto later = tracker.update({{{1.0, 9.0}, 0.3}}, 2.1);
  ASSERT_EQ(later.size(), 1u);
  EXPECT_GT(later[0].first, id);
}

}  // namespace
}  // namespace conav::sensing
