#include "server/core/geometry/scenario.h"

#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace conav::geometry {
namespace {

using ::testing::HasSubstr;

std::string error_of(const Scenario& s, double clearance_m) {
  try {
    validate_scenario(s, clearance_m);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioTest, BuiltinsAreValidWithTheDefaultClearance) {
  for (const std::string& name : builtin_scenario_names()) {
    const Scenario s = builtin_scenario(name);
    EXPECT_EQ(s.name, name);
    EXPECT_NO_THROW(validate_scenario(s, 0.25)) << name;
  }
}

TEST(ScenarioTest, DefaultIsTheSeedsRoom) {
  const Scenario s = builtin_scenario("default");
  EXPECT_EQ(s.map.obstacles.size(), 9u);
  EXPECT_DOUBLE_EQ(s.map.bounds.width_m(), 10.0);
  EXPECT_DOUBLE_EQ(s.map.bounds.height_m(), 10.0);
  // Opposite sides: start in the left fifth, goal in the right fifth.
  EXPECT_LT(s.start.x, 2.0);
  EXPECT_GT(s.goal.x, 8.0);
}

TEST(ScenarioTest, TrapBlocksTheStraightLineFromInsideACup) {
  const Scenario s = builtin_scenario("trap");
  // Walking the straight line start -> goal meets an obstacle...
  bool blocked = false;
  for (double t = 0.0; t <= 1.0; t += 0.01) {
    const Eigen::Vector2d p = (1 - t) * s.start.position() + t * s.goal.position();
    blocked = blocked || obstacle_clearance_m(s.map, p) < 0.0;
  }
  EXPECT_TRUE(blocked);
  // ...and the point just before the back wall has obstacles above and below it (a cup).
  const Eigen::Vector2d inside(5.3, 5.0);
  EXPECT_GT(obstacle_clearance_m(s.map, inside), 0.0);
  bool above = false, below = false;
  for (const Circle& c : s.map.obstacles) {
    above = above || (c.center.y() > 5.8 && std::abs(c.center.x() - inside.x()) < 0.6);
    below = below || (c.center.y() < 4.2 && std::abs(c.center.x() - inside.x()) < 0.6);
  }
  EXPECT_TRUE(above && below);
}

TEST(ScenarioTest, UnknownNameListsTheKnownOnes) {
  try {
    builtin_scenario("maze");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("'maze'"), HasSubstr("default"), HasSubstr("trap")));
  }
}

TEST(ScenarioTest, RejectsStartInsideAnObstacle) {
  Scenario s = builtin_scenario("default");
  s.start = {3.0, 5.2, 0.0};  // The centre of obstacle 0.
  EXPECT_THAT(error_of(s, 0.25), AllOf(HasSubstr("start pose"), HasSubstr("obstacle 0")));
}

TEST(ScenarioTest, RejectsGoalWithinTheClearance) {
  Scenario s = builtin_scenario("default");
  s.goal = {3.0 + 0.7 + 0.1, 5.2, 0.0};  // 0.1 m from obstacle 0's boundary.
  EXPECT_NO_THROW(validate_scenario(s, 0.05));
  EXPECT_THAT(error_of(s, 0.25), AllOf(HasSubstr("goal pose"), HasSubstr("clearance 0.25")));
}

TEST(ScenarioTest, RejectsPosesOutsideTheBounds) {
  Scenario s = builtin_scenario("default");
  s.goal = {10.5, 5.0, 0.0};
  EXPECT_THAT(error_of(s, 0.25), AllOf(HasSubstr("goal pose"), HasSubstr("outside the bounds")));
  s = builtin_scenario("default");
  s.start = {0.1, 5.0, 0.0};  // Inside, but closer to the wall than the clearance.
  EXPECT_THAT(error_of(s, 0.25), HasSubstr("outside the bounds"));
}

TEST(ScenarioTest, RejectsNonFinitePosesAndClearance) {
  Scenario s = builtin_scenario("default");
  s.start.theta = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(error_of(s, 0.25), AllOf(HasSubstr("start pose"), HasSubstr("non-finite")));
  EXPECT_THAT(error_of(builtin_scenario("default"), -1.0), HasSubstr("clearance"));
}

TEST(ScenarioTest, ValidatesTheMapFirst) {
  Scenario s = builtin_scenario("default");
  s.map.obstacles[3].radius_m = -1.0;
  EXPECT_THAT(error_of(s, 0.25), HasSubstr("obstacle 3"));
}

}  // namespace
}  // namespace conav::geometry
