#include "server/core/geometry/distance_field.h"

#include <cmath>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace conav::geometry {
namespace {

using ::testing::HasSubstr;

OccupancyGrid random_grid(std::uint32_t w, std::uint32_t h, double fill, std::uint64_t seed,
                          Pose2 origin = {}) {
  std::mt19937_64 rng(seed);
  std::bernoulli_distribution occupied(fill);
  OccupancyGrid g;
  g.width = w;
  g.height = h;
  g.resolution_m = 0.05;
  g.origin = origin;
  g.unknown_free = true;
  g.cells.resize(std::size_t{w} * h);
  for (auto& c : g.cells) c = occupied(rng) ? OccupancyGrid::kOccupied : 0;
  return g;
}

/// The distance from p to the nearest blocking cell's square, by looking at every cell.
double brute_clearance(const OccupancyGrid& g, const Eigen::Vector2d& p) {
  const Eigen::Vector2d q = g.to_grid(p);
  double best = std::numeric_limits<double>::infinity();
  for (std::uint32_t y = 0; y < g.height; ++y) {
    for (std::uint32_t x = 0; x < g.width; ++x) {
      if (!g.blocks(g.cells[g.index(x, y)])) continue;
      const double lo_x = x * g.resolution_m, lo_y = y * g.resolution_m;
      const double dx = std::max({lo_x - q.x(), 0.0, q.x() - lo_x - g.resolution_m});
      const double dy = std::max({lo_y - q.y(), 0.0, q.y() - lo_y - g.resolution_m});
      best = std::min(best, std::hypot(dx, dy));
    }
  }
  return best;
}

// Breaking it looks like: a nearest cell that is not the nearest (an envelope that drops a
// parabola), or one that does not block.
TEST(DistanceFieldTest, EachCellsNearestBlockingCellIsTheNearestByExhaustiveSearch) {
  for (std::uint64_t seed : {1, 2, 3}) {
    for (double fill : {0.002, 0.05, 0.4}) {
      const OccupancyGrid g = random_grid(37, 23, fill, seed);
      const DistanceField field(g);
      for (std::uint32_t y = 0; y < g.height; ++y) {
        for (std::uint32_t x = 0; x < g.width; ++x) {
          double best = std::numeric_limits<double>::infinity();
          for (std::uint32_t j = 0; j < g.height; ++j) {
            for (std::uint32_t i = 0; i < g.width; ++i) {
              if (g.blocks(g.cells[g.index(i, j)])) {
                best = std::min(best, std::hypot(double(i) - x, double(j) - y));
              }
            }
          }
          const std::uint32_t f = field.nearest(x, y);
          if (!std::isfinite(best)) {
            EXPECT_EQ(f, DistanceField::kNone);
            continue;
          }
          ASSERT_NE(f, DistanceField::kNone);
          EXPECT_TRUE(g.blocks(g.cells[f]));
          EXPECT_DOUBLE_EQ(std::hypot(double(f % g.width) - x, double(f / g.width) - y), best)
              << "cell " << x << ", " << y << " seed " << seed << " fill " << fill;
        }
      }
    }
  }
}

// Breaking it looks like: a clearance above the true one (the planner and CBF would let the
// robot closer than they think), or one far below it (doors too narrow to pass).
TEST(DistanceFieldTest, ClearanceIsALowerBoundWithinACellDiagonalOnATurnedGrid) {
  const Pose2 origin{-3.0, 2.0, 0.6};
  const OccupancyGrid g = random_grid(40, 30, 0.02, 7, origin);
  const DistanceField field(g);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ux(0.0, 40 * 0.05), uy(0.0, 30 * 0.05);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector2d p = g.to_map({ux(rng), uy(rng)});
    const double truth = brute_clearance(g, p);
    const double c = field.clearance_m(p);
    EXPECT_LE(c, truth + 1e-12);
    EXPECT_GE(c, truth - g.resolution_m * std::sqrt(2.0) - 1e-12);
  }
}

TEST(DistanceFieldTest, UnknownCellsAndOutsideBlockUnlessTheMapSaysUnknownFree) {
  OccupancyGrid g;
  g.width = 20;
  g.height = 10;
  g.resolution_m = 0.1;
  g.cells.assign(200, 0);
  g.cells[g.index(15, 5)] = OccupancyGrid::kUnknown;
  g.cells[g.index(2, 2)] = 50;  // Uncertain: unknown.
  const DistanceField blocked(g);
  // At cell (10, 5)'s centre: the unknown cell's centre is 0.5 m away (its square's bound
  // half a diagonal nearer), the grid's top edge 0.45 m.
  EXPECT_NEAR(blocked.clearance_m({1.05, 0.55}), 0.5 - 0.1 * std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(blocked.clearance_m({1.05, 0.95}), 0.05, 1e-9) << "the edge, 5 cm above";
  EXPECT_LT(blocked.clearance_m({-0.5, 0.5}), 0.0) << "outside the grid is unknown";
  g.unknown_free = true;
  const DistanceField free(g);
  EXPECT_TRUE(std::isinf(free.clearance_m({1.05, 0.55})));
  EXPECT_TRUE(std::isinf(free.clearance_m({-0.5, 0.5})));
}

TEST(DistanceFieldTest, NearbyCellsAreBlockingWithinRangeOneASectorAndIncludeTheNearest) {
  // A corridor: walls at rows 0 and 19 (1 m apart at 0.05 m), open ends.
  OccupancyGrid g;
  g.width = 200;
  g.height = 20;
  g.resolution_m = 0.05;
  g.unknown_free = true;
  g.cells.assign(std::size_t{200} * 20, 0);
  for (std::uint32_t x = 0; x < 200; ++x) {
    g.cells[g.index(x, 0)] = g.cells[g.index(x, 19)] = OccupancyGrid::kOccupied;
  }
  g.cells[g.index(120, 10)] = OccupancyGrid::kOccupied;  // A post ahead.
  const DistanceField field(g);
  const Eigen::Vector2d p(5.0, 0.3);  // Nearer the bottom wall.
  Eigen::Vector2d out[16];
  const std::size_t n = field.nearby_cells(p, 2.0, out);
  ASSERT_GE(n, 3U);
  bool bottom = false, top = false, post = false;
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_LE((out[i] - p).norm(), 2.0);
    const Eigen::Vector2d q = g.to_grid(out[i]) / g.resolution_m;
    const auto x = static_cast<std::uint32_t>(q.x()), y = static_cast<std::uint32_t>(q.y());
    EXPECT_TRUE(g.blocks(g.cells[g.index(x, y)]));
    bottom |= y == 0 && x == 100;  // Straight below: the nearest.
    top |= y == 19;
    post |= x == 120 && y == 10;
  }
  EXPECT_TRUE(bottom);
  EXPECT_TRUE(top);
  EXPECT_TRUE(post);
  EXPECT_EQ(field.nearby_cells({5.0, 0.5}, 0.1, out), 0U) << "nothing within 0.1 m";
}

TEST(DistanceFieldTest, BadGridsAreRefusedNamingTheField) {
  OccupancyGrid g = random_grid(4, 4, 0.1, 1);
  g.cells[3] = 101;
  EXPECT_THAT([&] { DistanceField f(g); }, ::testing::ThrowsMessage<std::invalid_argument>(
                                               HasSubstr("grid cell (3, 0) holds 101")));
  g = random_grid(4, 4, 0.1, 1);
  g.cells.pop_back();
  EXPECT_THAT([&] { DistanceField f(g); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("needs 16")));
  g = random_grid(4, 4, 0.1, 1);
  g.resolution_m = NAN;
  EXPECT_THAT([&] { DistanceField f(g); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("resolution")));
  g.resolution_m = 0.05;
  g.width = 5000;
  g.height = 5000;
  EXPECT_THAT([&] { DistanceField f(g); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("past the limit")));
}

TEST(DistanceFieldTest, AMapsClearanceCountsItsGrid) {
  OccupancyGrid g = random_grid(10, 10, 0.0, 1);
  g.cells[g.index(5, 5)] = OccupancyGrid::kOccupied;
  Map m;
  m.bounds = g.extent();
  m.obstacles.push_back({{10.0, 10.0}, 0.1});
  const Eigen::Vector2d p(0.275, 0.125);  // 0.15 m below the cell's centre.
  EXPECT_GT(obstacle_clearance_m(m, p), 1.0);
  m.grid = std::make_shared<DistanceField>(g);
  EXPECT_NEAR(obstacle_clearance_m(m, p), 0.15 - 0.05 * std::sqrt(0.5), 1e-9);
}

}  // namespace
}  // namespace conav::geometry
