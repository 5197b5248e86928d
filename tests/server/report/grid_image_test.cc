#include "server/report/grid_image.h"

#include <png.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "server/core/geometry/distance_field.h"
#include "server/report/scene_json.h"

namespace conav::report {
namespace {

using geometry::OccupancyGrid;
using ::testing::HasSubstr;

std::vector<std::uint8_t> unbase64(const std::string& s) {
  const std::string digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<std::uint8_t> out;
  std::uint32_t acc = 0;
  int bits = 0;
  for (char c : s) {
    if (c == '=') break;
    acc = (acc << 6) | static_cast<std::uint32_t>(digits.find(c));
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<std::uint8_t>((acc >> bits) & 0xFF));
    }
  }
  return out;
}

/// The picture decoded by libpng: grey and alpha, row by row from the top.
std::vector<std::uint8_t> decode(const std::string& uri, std::uint32_t* w, std::uint32_t* h) {
  const std::string prefix = "data:image/png;base64,";
  EXPECT_EQ(uri.substr(0, prefix.size()), prefix);
  const std::vector<std::uint8_t> bytes = unbase64(uri.substr(prefix.size()));
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  EXPECT_NE(png_image_begin_read_from_memory(&png, bytes.data(), bytes.size()), 0) << png.message;
  png.format = PNG_FORMAT_GA;
  std::vector<std::uint8_t> px(PNG_IMAGE_SIZE(png));
  EXPECT_NE(png_image_finish_read(&png, nullptr, px.data(), 0, nullptr), 0) << png.message;
  *w = png.width;
  *h = png.height;
  return px;
}

// Breaking it looks like: the picture upside down (row 0 is the map's bottom), unknown
// drawn as free, or a wall lost when a big grid is shrunk.
TEST(GridImageTest, TheGridsPictureHasItsTopRowLastAndKeepsWallsWhenShrunk) {
  OccupancyGrid g;
  g.width = 3;
  g.height = 2;
  g.resolution_m = 0.1;
  g.cells = {100, 0, OccupancyGrid::kUnknown, 0, 0, 0};  // Row 0: occupied, free, unknown.
  std::uint32_t w = 0, h = 0;
  const auto px = decode(grid_png_data_uri(g), &w, &h);
  ASSERT_EQ(w, 3U);
  ASSERT_EQ(h, 2U);
  // The picture's bottom row is the grid's row 0.
  EXPECT_EQ(px[(3 + 0) * 2 + 1], 255) << "occupied: opaque";
  EXPECT_EQ(px[(3 + 0) * 2 + 0], 0) << "occupied: black";
  EXPECT_EQ(px[(3 + 1) * 2 + 1], 0) << "free: transparent";
  EXPECT_GT(px[(3 + 2) * 2 + 1], 0) << "unknown: shown";
  EXPECT_EQ(px[0 * 2 + 1], 0) << "the top row is free";
  // 4,000 cells wide with one occupied column: shrunk, still there.
  OccupancyGrid big;
  big.width = 4000;
  big.height = 10;
  big.resolution_m = 0.05;
  big.cells.assign(40000, 0);
  for (std::uint32_t y = 0; y < 10; ++y) big.cells[big.index(2001, y)] = 100;
  const auto small = decode(grid_png_data_uri(big), &w, &h);
  EXPECT_LE(std::max(w, h), kMaxGridImagePx);
  int opaque = 0;
  for (std::size_t i = 1; i < small.size(); i += 2) opaque += small[i] == 255 ? 1 : 0;
  EXPECT_EQ(opaque, static_cast<int>(h)) << "one column of wall, every row";
}

TEST(GridImageTest, AGridMapsDrawingHasTheGridAsAnImageUnderTheMapAndTheSvgDrawsIt) {
  OccupancyGrid g;
  g.width = g.height = 4;
  g.resolution_m = 0.5;
  g.origin = {1.0, -1.0, 0.5};
  g.cells.assign(16, 0);
  g.cells[5] = 100;
  Scene scene;
  scene.map.grid = std::make_shared<geometry::DistanceField>(g);
  scene.map.bounds = g.extent();
  const nlohmann::json d = scene_drawing(scene);
  const nlohmann::json& first = d["layers"][0]["items"][0];
  EXPECT_EQ(d["layers"][0]["id"], "map");
  EXPECT_EQ(first["shape"], "image");
  EXPECT_EQ(first["id"], "grid");
  EXPECT_EQ(first["corner"], nlohmann::json::array({1.0, -1.0}));
  EXPECT_EQ(first["size"], nlohmann::json::array({2.0, 2.0}));
  EXPECT_DOUBLE_EQ(first["yaw"].get<double>(), 0.5);
  const std::string svg = render_svg(d);
  EXPECT_THAT(svg, HasSubstr("<image "));
  EXPECT_THAT(svg, HasSubstr("rotate(-28.6"));
  EXPECT_THAT(svg, HasSubstr("href=\"data:image/png;base64,"));
}

}  // namespace
}  // namespace conav::report
