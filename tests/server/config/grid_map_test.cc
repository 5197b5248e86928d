// map_server maps (YAML + PGM/PNG) read as map_server reads them, and written back so that
// they read the same.
#include "server/config/grid_map.h"

#include <png.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "server/config/map_yaml.h"
#include "server/core/geometry/distance_field.h"

namespace conav::config {
namespace {

using geometry::OccupancyGrid;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
constexpr std::uint8_t U = OccupancyGrid::kUnknown;

class GridMapTest : public ::testing::Test {
 protected:
  GridMapTest() {
    dir_ = std::filesystem::temp_directory_path() /
           ("conav_grid_map_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  ~GridMapTest() override { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  void write(const std::string& name, const std::string& bytes) const {
    std::ofstream(path(name), std::ios::binary) << bytes;
  }
  /// The 3 x 2 image: top row occupied (0), free (254), between (205); bottom row free,
  /// free, occupied.
  static std::string pgm_p5() {
    return std::string("P5\n# a comment\n3 2\n255\n") + std::string("\x00\xfe\xcd\xfe\xfe\x00", 6);
  }
  MapDocument load(const std::string& yaml) const {
    write("map.yaml", yaml);
    return load_map_file(path("map.yaml"));
  }
  std::filesystem::path dir_;
};

const OccupancyGrid& grid_of(const MapDocument& d) { return d.map.grid->grid(); }

TEST_F(GridMapTest, ATrinaryPgmReadsAsMapServerReadsItTheImagesTopTheMapsTop) {
  write("room.pgm", pgm_p5());
  const MapDocument d = load(
      "image: room.pgm\nresolution: 0.5\norigin: [1.0, 2.0, 0.0]\n"
      "occupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n");
  const OccupancyGrid& g = grid_of(d);
  EXPECT_EQ(g.width, 3U);
  EXPECT_EQ(g.height, 2U);
  // Row 0 of the grid is the image's bottom row.
  EXPECT_THAT(g.cells, ElementsAre(0, 0, 100, 100, 0, U));
  EXPECT_DOUBLE_EQ(d.map.bounds.x_min, 1.0);
  EXPECT_DOUBLE_EQ(d.map.bounds.y_min, 2.0);
  EXPECT_DOUBLE_EQ(d.map.bounds.x_max, 2.5);
  EXPECT_DOUBLE_EQ(d.map.bounds.y_max, 3.0);
  // The same as text (P2), with a smaller maxval scaled up.
  write("room2.pgm", "P2\n3 2\n15\n0 15 12\n15 15 0\n");
  const MapDocument t =
      load("image: room2.pgm\nresolution: 0.5\norigin: [1.0, 2.0, 0.0]\nfree_thresh: 0.196\n");
  EXPECT_THAT(grid_of(t).cells, ElementsAre(0, 0, 100, 100, 0, U));  // 12/15 -> 204: between.
  // With nav2's default free_thresh, 0.25, map_saver's unknown shade (205: p = 0.196) is free.
  EXPECT_THAT(grid_of(load("image: room.pgm\nresolution: 0.5\norigin: [1.0, 2.0, 0.0]\n")).cells,
              ElementsAre(0, 0, 100, 100, 0, 0));
}

TEST_F(GridMapTest, NegateScaleRawUnknownFreeAndATurnedOrigin) {
  write("room.pgm", pgm_p5());
  const std::string head = "image: room.pgm\nresolution: 0.5\norigin: [0, 0, 1.5707963267948966]\n";
  // negate: p = shade / 255, so 205 is 0.804: occupied.
  EXPECT_THAT(grid_of(load(head + "negate: 1\n")).cells, ElementsAre(100, 100, 0, 0, 100, 100));
  // scale: 205 is p = 0.196, between free 0.1 and occupied 0.65: 99 (0.196 - 0.1) / 0.55.
  EXPECT_THAT(grid_of(load(head + "mode: scale\nfree_thresh: 0.1\n")).cells,
              ElementsAre(0, 0, 100, 100, 0, 17));
  write("raw.pgm", std::string("P5 2 1 255\n", 11) + std::string("\x00\x64", 2));
  EXPECT_THAT(grid_of(load("image: raw.pgm\nresolution: 1\norigin: [0, 0, 0]\nmode: raw\n")).cells,
              ElementsAre(0, 100));
  const MapDocument f = load(head + "unknown: free\nfree_thresh: 0.196\n");
  EXPECT_TRUE(grid_of(f).unknown_free);
  // Turned a quarter: the grid's x runs along the map's y.
  EXPECT_NEAR(f.map.bounds.x_min, -1.0, 1e-12);
  EXPECT_NEAR(f.map.bounds.x_max, 0.0, 1e-12);
  EXPECT_NEAR(f.map.bounds.y_max, 1.5, 1e-12);
}

TEST_F(GridMapTest, APngGreyOrRgbReadsAsThePgm) {
  for (const bool rgb : {false, true}) {
    png_image png{};
    png.version = PNG_IMAGE_VERSION;
    png.width = 3;
    png.height = 2;
    png.format = rgb ? PNG_FORMAT_RGB : PNG_FORMAT_GRAY;
    std::vector<std::uint8_t> px;
    for (std::uint8_t v : {0, 254, 205, 254, 254, 0}) {
      for (int c = 0; c < (rgb ? 3 : 1); ++c) px.push_back(v);
    }
    ASSERT_NE(png_image_write_to_file(&png, path("room.png").c_str(), 0, px.data(), 0, nullptr), 0);
    const MapDocument d =
        load("image: room.png\nresolution: 0.5\norigin: [0, 0, 0]\nfree_thresh: 0.196\n");
    EXPECT_THAT(grid_of(d).cells, ElementsAre(0, 0, 100, 100, 0, U)) << "rgb " << rgb;
  }
}

// Breaking it looks like: a grid that comes back different (rows flipped, unknown turned
// free, the scale values rounded away), or a YAML map_server cannot read.
TEST_F(GridMapTest, AWrittenPairReadsBackAsTheSameGrid) {
  OccupancyGrid g;
  g.width = 4;
  g.height = 3;
  g.resolution_m = 0.05;
  g.origin = {-1.25, 3.5, 0.3};
  g.cells = {0, 100, U, 0, 0, 0, 100, 100, U, U, 0, 0};
  for (const bool scaled : {false, true}) {
    if (scaled) g.cells[1] = 42;  // Not trinary: written raw.
    g.unknown_free = scaled;
    geometry::Map m;
    m.grid = std::make_shared<geometry::DistanceField>(g);
    m.bounds = m.grid->grid().extent();
    m.obstacles = {{{1.0, 2.0}, 0.3}};
    if (scaled) m.bounds = {-1.0, 3.5, 0.5, 4.0};  // Not the grid's extent: written out.
    write_map_server(m, "lab", path("out.yaml"), path("out.pgm"));
    const MapDocument d = load_map_file(path("out.yaml"));
    EXPECT_EQ(grid_of(d).cells, g.cells);
    EXPECT_EQ(grid_of(d).width, 4U);
    EXPECT_EQ(grid_of(d).origin, g.origin);
    EXPECT_DOUBLE_EQ(grid_of(d).resolution_m, 0.05);
    EXPECT_EQ(grid_of(d).unknown_free, scaled);
    ASSERT_EQ(d.map.obstacles.size(), 1U);
    EXPECT_EQ(d.name, "lab");
    EXPECT_EQ(d.map.bounds.x_min, m.bounds.x_min);
    EXPECT_EQ(d.map.bounds.y_max, m.bounds.y_max);
    std::ifstream y(path("out.yaml"));
    const std::string yaml((std::istreambuf_iterator<char>(y)), std::istreambuf_iterator<char>());
    EXPECT_THAT(yaml, HasSubstr("image: out.pgm\n"));
    EXPECT_THAT(yaml, HasSubstr(scaled ? "mode: raw\n" : "mode: trinary\n"));
  }
}

TEST_F(GridMapTest, BadFilesGetOneLineNamingTheField) {
  write("room.pgm", pgm_p5());
  const std::string head = "image: room.pgm\nresolution: 0.5\norigin: [0, 0, 0]\n";
  const auto error = [&](const std::string& yaml) {
    try {
      load(yaml);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error("image: nowhere.pgm\nresolution: 0.5\norigin: [0, 0, 0]\n"),
              HasSubstr("nowhere.pgm: cannot be read"));
  EXPECT_THAT(error(head + "occupied_thresh: 1.5\n"),
              HasSubstr("occupied_thresh must be in [0, 1]"));
  EXPECT_THAT(error(head + "free_thresh: 0.7\n"),
              HasSubstr("free_thresh (0.700000) must be below"));
  EXPECT_THAT(error(head + "mode: fancy\n"), HasSubstr("mode must be trinary, scale or raw"));
  EXPECT_THAT(error(head + "negate: 2\n"), HasSubstr("negate must be 0 or 1"));
  EXPECT_THAT(error(head + "unknown: maybe\n"), HasSubstr("unknown must be free or occupied"));
  EXPECT_THAT(error(head + "colour: red\n"), HasSubstr("unknown key 'colour'"));
  EXPECT_THAT(error("image: room.pgm\norigin: [0, 0, 0]\n"), HasSubstr("needs resolution"));
  EXPECT_THAT(error("image: room.pgm\nresolution: 0\norigin: [0, 0, 0]\n"),
              HasSubstr("resolution must be in [0.001, 10]"));
  write("short.pgm", "P5\n3 2\n255\n\x01\x02");
  EXPECT_THAT(error("image: short.pgm\nresolution: 1\norigin: [0, 0, 0]\n"),
              HasSubstr("needs 6 bytes of pixels, the file has 2"));
  write("huge.pgm", "P5\n5000 5000\n255\n");
  EXPECT_THAT(error("image: huge.pgm\nresolution: 1\norigin: [0, 0, 0]\n"),
              HasSubstr("past the limit of 16777216 cells"));
  EXPECT_THAT(error("image: /dev/zero\nresolution: 1\norigin: [0, 0, 0]\n"),
              HasSubstr("/dev/zero: is not a regular file"));
  write("text.pgm", "not an image");
  EXPECT_THAT(error("image: text.pgm\nresolution: 1\norigin: [0, 0, 0]\n"),
              HasSubstr("neither a PGM"));
  write("raw.pgm", std::string("P5 1 1 255\n", 11) + "\x80");
  EXPECT_THAT(error("image: raw.pgm\nresolution: 1\norigin: [0, 0, 0]\nmode: raw\n"),
              HasSubstr("raw pixels are 0-100 or 255"));
}

}  // namespace
}  // namespace conav::config
