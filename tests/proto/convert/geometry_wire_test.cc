#include "proto/convert/geometry_wire.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "proto/convert/wire_error.h"
#include "proto/convert/wire_limits.h"

namespace conav::convert {
namespace {

using ::testing::HasSubstr;

TEST(GeometryWireTest, PosesVectorsAndMapsRoundTrip) {
  const geometry::Pose2 p{1.5, -2.25, 0.75};
  EXPECT_EQ(from_proto(to_proto(p)), p);
  EXPECT_EQ(from_proto(to_proto(Eigen::Vector2d(3, -4))), Eigen::Vector2d(3, -4));
  geometry::Map m;
  m.bounds = {0, 1, 10, 11};
  m.obstacles = {{{2, 3}, 0.5}, {{4, 5}, 0.25}};
  const v1::Map wire = to_proto(m, "two");
  EXPECT_EQ(wire.name(), "two");
  const geometry::Map back = from_proto(wire);
  EXPECT_EQ(back.bounds.x_max, 10);
  EXPECT_EQ(back.bounds.y_min, 1);
  ASSERT_EQ(back.obstacles.size(), 2u);
  EXPECT_EQ(back.obstacles[1].center, Eigen::Vector2d(4, 5));
  EXPECT_EQ(back.obstacles[1].radius_m, 0.25);
}

TEST(GeometryWireTest, ANonFinitePoseIsRefusedNamingTheField) {
  v1::Pose2D p = to_proto(geometry::Pose2{1, 2, 3});
  EXPECT_NO_THROW(checked_pose(p, "start"));
  p.set_theta_rad(NAN);
  try {
    checked_pose(p, "start");
    FAIL() << "a NaN heading was accepted";
  } catch (const WireError& e) {
    EXPECT_THAT(e.what(), HasSubstr("start must be finite"));
  }
  p.set_theta_rad(0);
  p.set_x_m(INFINITY);
  EXPECT_THROW(checked_pose(p, "goal"), WireError);
}

TEST(GeometryWireTest, AMapOverTheObstacleLimitIsRefused) {
  v1::Map m;
  m.set_x_max_m(100);
  m.set_y_max_m(100);
  for (std::size_t i = 0; i < kMaxMapObstacles; ++i) m.add_obstacles()->set_radius_m(0.1);
  EXPECT_EQ(from_proto(m).obstacles.size(), kMaxMapObstacles);
  m.add_obstacles()->set_radius_m(0.1);
  try {
    from_proto(m);
    FAIL() << "a map over the limit was accepted";
  } catch (const WireError& e) {
    EXPECT_THAT(e.what(), HasSubstr("at most 10000 obstacles, got 10001"));
  }
}

}  // namespace
}  // namespace conav::convert
