#include "server/core/sensing/camera_simulator.h"

#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace conav::sensing {
namespace {

const geometry::Bounds kRoom{0, 0, 10, 6};

/// How many of the middle row's pixels (at the horizon) are the red of a circle.
int red_at_horizon(const RgbImage& img, int from, int to) {
  int n = 0;
  for (int x = from; x < to; ++x) {
    const std::uint8_t* px = img.at(x, img.height / 2);
    n += px[0] > 2 * px[1] && px[0] > 2 * px[2];
  }
  return n;
}

TEST(CameraSimulatorTest, AnObstacleAheadFillsTheMiddleAndGrowsAsTheRobotComesCloser) {
  const std::vector<geometry::Circle> person{{Eigen::Vector2d(6, 3), 0.3}};
  const CameraModel m;
  const RgbImage far = render_camera(person, kRoom, {1, 3, 0}, m);
  ASSERT_EQ(far.width, 320);
  ASSERT_EQ(far.rgb.size(), 320u * 240u * 3u);
  const RgbImage near = render_camera(person, kRoom, {4, 3, 0}, m);
  const int far_red = red_at_horizon(far, 0, 320), near_red = red_at_horizon(near, 0, 320);
  EXPECT_GT(far_red, 5);
  EXPECT_GT(near_red, 2 * far_red) << "closer, wider";
  EXPECT_EQ(red_at_horizon(near, 0, 100), 0) << "it stands in the middle, not at the edges";
  // Turned to the left, the obstacle goes to the image's right.
  const RgbImage turned = render_camera(person, kRoom, {4, 3, 0.4}, m);
  EXPECT_GT(red_at_horizon(turned, 160, 320), red_at_horizon(turned, 0, 160));
  // Sky above, floor below, with nothing in front but the far wall.
  const RgbImage empty = render_camera({}, kRoom, {1, 3, 0}, m);
  EXPECT_EQ(red_at_horizon(empty, 0, 320), 0);
  EXPECT_GT(empty.at(160, 2)[2], empty.at(160, 2)[0]) << "blue sky";
  EXPECT_LT(empty.at(160, 237)[2], empty.at(160, 237)[0]) << "a brown floor";
}

TEST(CameraSimulatorTest, AGridWallAheadIsDrawnAndHidesWhatIsBehindIt) {
  geometry::OccupancyGrid g;
  g.width = 100;
  g.height = 60;
  g.resolution_m = 0.1;
  g.cells.assign(100 * 60, 0);
  for (std::uint32_t y = 0; y < 60; ++y) g.cells[g.index(50, y)] = 100;  // A wall at x = 5 m.
  const std::vector<geometry::Circle> behind{{Eigen::Vector2d(7, 3), 0.5}};
  const RgbImage img = render_camera(behind, kRoom, {1, 3, 0}, {}, &g);
  EXPECT_EQ(red_at_horizon(img, 0, 320), 0) << "the wall is in front of it";
  EXPECT_GT(red_at_horizon(render_camera(behind, kRoom, {1, 3, 0}, {}), 0, 320), 0)
      << "without the wall it is seen";
}

TEST(CameraSimulatorTest, TheTimeStripReadsBackAndAMisreadIsNotBelieved) {
  RgbImage img = render_camera({}, kRoom, {1, 3, 0}, {});
  EXPECT_FALSE(read_time_strip(img).has_value()) << "no strip painted yet";
  for (const std::uint64_t t : {0ull, 1ull, 1'766'000'000'123'456ull, ~0ull}) {
    paint_time_strip(img, t);
    EXPECT_EQ(read_time_strip(img), t);
  }
  paint_time_strip(img, 42);  // Then block 5's middle inverted: its bit and complement agree.
  for (int y = 2; y < 6; ++y) {
    for (int x = 8 * 5 + 2; x < 8 * 5 + 6; ++x) {
      std::uint8_t* px = img.at(x, y);
      px[0] = px[1] = px[2] = static_cast<std::uint8_t>(255 - px[0]);
    }
  }
  EXPECT_FALSE(read_time_strip(img).has_value()) << "a bit and its complement disagree";
  CameraModel tiny;
  tiny.width = 100;
  EXPECT_THROW(render_camera({}, kRoom, {1, 3, 0}, tiny), std::invalid_argument);
}

}  // namespace
}  // namespace conav::sensing
