#include "devices/dds/tf_pose.h"

#include <cmath>

#include <gtest/gtest.h>

namespace conav::devices::dds {
namespace {

using namespace std::chrono_literals;
const DeviceTime t0{std::chrono::seconds(100)};

Odometry odometry(DeviceTime at) {
  Odometry o;
  o.pose = {9.0, 9.0, 1.0};  // Its own pose is not used: odom -> base_link comes from TF.
  o.speed_mps = 0.4;
  o.yaw_rate_radps = -0.2;
  o.stamp = at;
  return o;
}

TEST(TfPoseTest, MapToBaseIsMapToOdomComposedWithOdomToBase) {
  const TimedTransform map_odom{{1.0, 2.0, M_PI / 2}, t0, false};
  const TimedTransform odom_base{{3.0, 0.0, 0.1}, t0 + 10ms, false};
  const auto p = localized(map_odom, odom_base, odometry(t0 + 10ms), t0 + 20ms, 1000ms);
  ASSERT_TRUE(p);
  // odom's x axis is the map's y: 3 m along it from (1, 2).
  EXPECT_NEAR(p->pose.x, 1.0, 1e-12);
  EXPECT_NEAR(p->pose.y, 5.0, 1e-12);
  EXPECT_NEAR(p->pose.theta, M_PI / 2 + 0.1, 1e-12);
  EXPECT_EQ(p->speed_mps, 0.4);
  EXPECT_EQ(p->yaw_rate_radps, -0.2);
  EXPECT_EQ(p->stamp, t0 + 10ms) << "as fresh as odom -> base_link";
  EXPECT_FALSE(localized(std::nullopt, odom_base, odometry(t0), t0, 1000ms));
  EXPECT_FALSE(localized(map_odom, std::nullopt, odometry(t0), t0, 1000ms));
  EXPECT_FALSE(localized(map_odom, odom_base, std::nullopt, t0, 1000ms));
}

// Breaking it looks like: a robot driving on a map -> odom that localization stopped sending
// (the pose drifts with the odometry while the CBF guards the old place).
TEST(TfPoseTest, AMapToOdomPastItsTimeoutMakesThePoseStaleAStaticOneNever) {
  const TimedTransform map_odom{{0, 0, 0}, t0, false};
  const TimedTransform odom_base{{1, 0, 0}, t0 + 1500ms, false};
  const auto fresh = localized(map_odom, odom_base, odometry(t0 + 1500ms), t0 + 900ms, 1000ms);
  EXPECT_EQ(fresh->stamp, t0 + 1500ms);
  const auto lost = localized(map_odom, odom_base, odometry(t0 + 1500ms), t0 + 1500ms, 1000ms);
  EXPECT_EQ(lost->stamp, t0) << "map -> odom's own arrival: stale to the base hold";
  const TimedTransform fixed{{0, 0, 0}, t0, true};
  EXPECT_EQ(localized(fixed, odom_base, odometry(t0 + 1500ms), t0 + 60s, 1000ms)->stamp,
            t0 + 1500ms);
  // Odometry older than the transform: the twist is that old.
  EXPECT_EQ(localized(map_odom, odom_base, odometry(t0 + 5ms), t0 + 900ms, 1000ms)->stamp,
            t0 + 5ms);
}

TEST(TfPoseTest, JumpsAreMeasuredInMetresAndWrappedRadians) {
  const auto [m, rad] = transform_jump({0, 0, 3.1}, {0.3, 0.4, -3.1});
  EXPECT_NEAR(m, 0.5, 1e-12);
  EXPECT_NEAR(rad, 2 * M_PI - 6.2, 1e-12);
}

}  // namespace
}  // namespace conav::devices::dds
