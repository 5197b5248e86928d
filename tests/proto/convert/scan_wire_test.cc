#include "proto/convert/scan_wire.h"

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "proto/convert/wire_error.h"
#include "proto/convert/wire_limits.h"

namespace conav::convert {
namespace {

using ::testing::HasSubstr;

sensing::LaserScan scan_of(std::size_t beams) {
  sensing::LaserScan s;
  s.angle_min_rad = -std::numbers::pi / 2;
  s.angle_increment_rad = std::numbers::pi / static_cast<double>(beams - 1);
  s.range_min_m = 0.1;
  s.range_max_m = 8.0;
  s.ranges_m.assign(beams, 2.5f);
  return s;
}

TEST(ScanWireTest, AScanGoesOnTheWireAsTheLaserHadItWithItsPlaceInTheMap) {
  sensing::LaserScan s = scan_of(181);
  s.ranges_m[3] = std::numeric_limits<float>::infinity();  // No return: sent as it is.
  s.ranges_m[4] = std::numeric_limits<float>::quiet_NaN();
  const v1::LaserScan w = to_proto(s, {2.0, 3.0, 0.5}, 1.7e9);
  EXPECT_EQ(w.stamp_s(), 1.7e9);
  EXPECT_EQ(w.laser_pose().x_m(), 2.0);
  EXPECT_EQ(w.laser_pose().theta_rad(), 0.5);
  EXPECT_EQ(w.angle_min_rad(), s.angle_min_rad);
  EXPECT_EQ(w.angle_increment_rad(), s.angle_increment_rad);
  EXPECT_EQ(w.range_max_m(), 8.0);
  ASSERT_EQ(w.ranges_m_size(), 181);
  EXPECT_EQ(w.ranges_m(0), 2.5f);
  EXPECT_TRUE(std::isinf(w.ranges_m(3)));
  EXPECT_NO_THROW(check(w)) << "a range that is no return is no error";
}

TEST(ScanWireTest, EachFieldOutOfItsRangeIsRefusedByName) {
  const v1::LaserScan good = to_proto(scan_of(360), {1, 1, 0}, 1.7e9);
  ASSERT_NO_THROW(check(good));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const struct {
    const char* field;
    std::function<void(v1::LaserScan&)> spoil;
  } cases[] = {
      {"stamp_s", [](v1::LaserScan& s) { s.set_stamp_s(0); }},
      {"stamp_s", [&](v1::LaserScan& s) { s.set_stamp_s(nan); }},
      {"laser_pose", [&](v1::LaserScan& s) { s.mutable_laser_pose()->set_theta_rad(nan); }},
      {"laser_pose", [](v1::LaserScan& s) { s.mutable_laser_pose()->set_x_m(2e6); }},
      {"ranges_m", [](v1::LaserScan& s) { s.clear_ranges_m(); }},
      {"ranges_m",
       [](v1::LaserScan& s) { s.mutable_ranges_m()->Resize(kMaxScanRanges + 1, 1.0f); }},
      {"angle_min_rad", [](v1::LaserScan& s) { s.set_angle_min_rad(7.0); }},
      {"angle_increment_rad", [](v1::LaserScan& s) { s.set_angle_increment_rad(0); }},
      {"angle_increment_rad", [](v1::LaserScan& s) { s.set_angle_increment_rad(0.1); }},  // 36 rad.
      {"range_min_m", [](v1::LaserScan& s) { s.set_range_min_m(-0.1); }},
      {"range_max_m", [](v1::LaserScan& s) { s.set_range_max_m(0.05); }},
      {"range_max_m", [](v1::LaserScan& s) { s.set_range_max_m(1e4); }},
      {"range_max_m", [&](v1::LaserScan& s) { s.set_range_max_m(nan); }},
  };
  for (const auto& c : cases) {
    v1::LaserScan bad = good;
    c.spoil(bad);
    try {
      check(bad);
      ADD_FAILURE() << c.field << " was taken";
    } catch (const WireError& e) {
      EXPECT_THAT(e.what(), HasSubstr(std::string("scan.") + c.field));
    }
  }
}

}  // namespace
}  // namespace conav::convert
