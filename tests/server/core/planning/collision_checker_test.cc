#include "server/core/planning/collision_checker.h"

#include <gtest/gtest.h>

namespace conav::planning {
namespace {

using geometry::Pose2;

geometry::Map room() { return {{0, 0, 10, 10}, {{Eigen::Vector2d(5, 5), 1.0}}}; }

TEST(CollisionCheckerTest, InflatesObstaclesAndShrinksBoundsByTheClearance) {
  const CollisionChecker c(room(), 0.5);
  EXPECT_TRUE(c.is_free(Eigen::Vector2d(6.6, 5.0)));
  EXPECT_FALSE(c.is_free(Eigen::Vector2d(6.4, 5.0)));  // 0.4 m from the boundary.
  EXPECT_FALSE(c.is_free(Eigen::Vector2d(5.0, 5.0)));
  EXPECT_TRUE(c.is_free(Eigen::Vector2d(0.5, 0.5)));
  EXPECT_FALSE(c.is_free(Eigen::Vector2d(0.4, 3.0)));
  EXPECT_FALSE(c.is_free(Eigen::Vector2d(11.0, 3.0)));
}

TEST(CollisionCheckerTest, ATrajectoryIsFreeOnlyIfEveryPointIs) {
  const CollisionChecker c(room(), 0.25);
  const std::vector<Pose2> clear{{1, 1, 0}, {2, 1, 0}, {3, 1, 0}};
  std::vector<Pose2> through = clear;
  through.push_back({5, 4.2, 0});
  EXPECT_TRUE(c.is_free(clear));
  EXPECT_FALSE(c.is_free(through));
}

TEST(CollisionCheckerTest, RejectsInvalidMapsAndClearances) {
  geometry::Map bad = room();
  bad.obstacles[0].radius_m = -1;
  EXPECT_THROW(CollisionChecker(bad, 0.1), std::invalid_argument);
  EXPECT_THROW(CollisionChecker(room(), -0.1), std::invalid_argument);
  EXPECT_THROW(CollisionChecker(room(), NAN), std::invalid_argument);
}

}  // namespace
}  // namespace conav::planning
