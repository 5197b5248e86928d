#include "server/core/geometry/map.h"

#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace conav::geometry {
namespace {

using ::testing::HasSubstr;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Map room() { return Map{{0.0, 0.0, 10.0, 10.0}, {{Eigen::Vector2d(5.0, 5.0), 1.0}}}; }

std::string error_of(const Map& m) {
  try {
    validate_map(m);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(MapTest, AcceptsAValidMap) { EXPECT_NO_THROW(validate_map(room())); }

TEST(MapTest, RejectsNonFiniteBounds) {
  Map m = room();
  m.bounds.x_max = kNaN;
  EXPECT_THAT(error_of(m), HasSubstr("bounds must be finite"));
  m = room();
  m.bounds.y_min = -kInf;
  EXPECT_THAT(error_of(m), HasSubstr("bounds must be finite"));
}

TEST(MapTest, RejectsEmptyAndInvertedBounds) {
  Map m = room();
  m.bounds.x_max = m.bounds.x_min;
  EXPECT_THAT(error_of(m), HasSubstr("empty or inverted"));
  m = room();
  m.bounds.y_min = 11.0;
  EXPECT_THAT(error_of(m), AllOf(HasSubstr("empty or inverted"), HasSubstr("y [11, 10]")));
}

TEST(MapTest, RejectsNonPositiveRadius) {
  Map m = room();
  m.obstacles[0].radius_m = 0.0;
  EXPECT_THAT(error_of(m), AllOf(HasSubstr("obstacle 0"), HasSubstr("radius 0")));
  m.obstacles[0].radius_m = -2.0;
  EXPECT_THAT(error_of(m), HasSubstr("radius -2"));
}

TEST(MapTest, RejectsNonFiniteObstacle) {
  Map m = room();
  m.obstacles.push_back({Eigen::Vector2d(kNaN, 1.0), 0.5});
  EXPECT_THAT(error_of(m), AllOf(HasSubstr("obstacle 1"), HasSubstr("non-finite")));
  m.obstacles[1] = {Eigen::Vector2d(1.0, 1.0), kInf};
  EXPECT_THAT(error_of(m), HasSubstr("non-finite"));
}

TEST(MapTest, ClearancesAreSignedDistances) {
  const Map m = room();
  EXPECT_DOUBLE_EQ(obstacle_clearance_m(m, {8.0, 5.0}), 2.0);
  EXPECT_DOUBLE_EQ(obstacle_clearance_m(m, {5.5, 5.0}), -0.5);
  EXPECT_TRUE(std::isinf(obstacle_clearance_m(Map{m.bounds, {}}, {1.0, 1.0})));
  EXPECT_DOUBLE_EQ(bounds_clearance_m(m.bounds, {1.0, 7.0}), 1.0);
  EXPECT_DOUBLE_EQ(bounds_clearance_m(m.bounds, {-1.0, 7.0}), -1.0);
  EXPECT_TRUE(m.bounds.contains({0.5, 9.5}, 0.5));
  EXPECT_FALSE(m.bounds.contains({0.4, 9.5}, 0.5));
}

}  // namespace
}  // namespace conav::geometry
