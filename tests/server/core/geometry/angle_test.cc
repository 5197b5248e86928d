#include "server/core/geometry/angle.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

namespace conav::geometry {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(WrapAngleTest, MapsIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(wrap_angle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);
  EXPECT_NEAR(wrap_angle(3.0 * kPi / 2.0), -kPi / 2.0, 1e-12);
  EXPECT_NEAR(wrap_angle(-5.0 * kPi / 2.0), -kPi / 2.0, 1e-12);
  EXPECT_NEAR(wrap_angle(40.0 * kPi + 0.1), 0.1, 1e-9);
}

}  // namespace
}  // namespace conav::geometry

namespace conav::geometry {
namespace {

/// The reference: what wrap_angle was, and what the planner's stored trees were made with.
double wrap_by_remainder(double a) {
  const double r = std::remainder(a, 2.0 * std::numbers::pi);
  return r <= -std::numbers::pi ? r + 2.0 * std::numbers::pi : r;
}

TEST(WrapAngleTest, IsBitForBitTheRemainderWrapIncludingTheEdges) {
  std::vector<double> angles;
  for (const double edge : {kPi, 2.0 * kPi, 3.0 * kPi}) {
    for (const double sign : {1.0, -1.0}) {
      double a = sign * edge;
      for (int i = 0; i < 4; ++i) a = std::nextafter(a, 0.0);
      for (int i = 0; i < 9; ++i, a = std::nextafter(a, sign * 1e9)) angles.push_back(a);
    }
  }
  std::uint64_t state = 12345;
  for (int i = 0; i < 200000; ++i) {  // Uniform over (-7 pi, 7 pi), a fixed sequence.
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    angles.push_back((static_cast<double>(state >> 11) * 0x1.0p-53 - 0.5) * 14.0 * kPi);
  }
  for (const double a : angles) {
    ASSERT_EQ(std::bit_cast<std::uint64_t>(wrap_angle(a)),
              std::bit_cast<std::uint64_t>(wrap_by_remainder(a)))
        << std::hexfloat << a;
  }
}

}  // namespace
}  // namespace conav::geometry
