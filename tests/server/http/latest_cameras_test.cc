// The operator page's camera frames: kept at most max_fps a second per session, numbered,
// one per session, forgotten once old.
#include "server/http/latest_cameras.h"

#include <gtest/gtest.h>

namespace conav::http {
namespace {

using std::chrono::milliseconds;

TEST(LatestCamerasTest, KeepsTheNewestFrameOfEachSessionAtMostMaxFpsASecond) {
  LatestCameras cameras(10.0);
  const auto t0 = std::chrono::steady_clock::time_point{} + std::chrono::hours(1);
  EXPECT_FALSE(cameras.latest("a").has_value());
  cameras.put("a", "first", 1.0, t0);
  cameras.put("a", "too soon", 1.05, t0 + milliseconds(50));  // 1/10 s not yet past.
  ASSERT_TRUE(cameras.latest("a").has_value());
  EXPECT_EQ(*cameras.latest("a")->jpeg, "first");
  cameras.put("b", "other", 2.0, t0 + milliseconds(60));  // Another session: its own pace.
  cameras.put("a", "second", 1.1, t0 + milliseconds(100));
  const auto a = cameras.latest("a"), b = cameras.latest("b");
  ASSERT_TRUE(a && b);
  EXPECT_EQ(*a->jpeg, "second");
  EXPECT_DOUBLE_EQ(a->image_stamp_s, 1.1);
  EXPECT_EQ(*b->jpeg, "other");
  EXPECT_EQ(a->number, 3u) << "numbered across sessions, newest highest";
  EXPECT_EQ(b->number, 2u);
}

TEST(LatestCamerasTest, AFrameOlderThanKForgetIsDroppedAtTheNextPut) {
  LatestCameras cameras;
  const auto t0 = std::chrono::steady_clock::time_point{} + std::chrono::hours(1);
  cameras.put("closed", "old", 1.0, t0);
  cameras.put("live", "new", 2.0, t0 + LatestCameras::kForget - milliseconds(1));
  EXPECT_TRUE(cameras.latest("closed").has_value()) << "not yet too old";
  cameras.put("live", "newer", 3.0, t0 + LatestCameras::kForget + milliseconds(200));
  EXPECT_FALSE(cameras.latest("closed").has_value());
  EXPECT_EQ(*cameras.latest("live")->jpeg, "newer");
}

}  // namespace
}  // namespace conav::http
