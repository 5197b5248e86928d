#include "server/core/guidance/grid_obstacles.h"

#include <cmath>

#include <gtest/gtest.h>

namespace conav::guidance {
namespace {

std::shared_ptr<const geometry::DistanceField> wall_at_x(std::uint32_t column) {
  geometry::OccupancyGrid g;
  g.width = g.height = 100;
  g.resolution_m = 0.05;
  g.unknown_free = true;
  g.cells.assign(10000, 0);
  for (std::uint32_t y = 0; y < 100; ++y) g.cells[g.index(column, y)] = 100;
  return std::make_shared<geometry::DistanceField>(g);
}

// Breaking it looks like: a search on every step (the cost the cache is for), a tail left
// stale after the list was rebuilt, or cells that are not the wall's.
TEST(GridObstaclesTest, SearchesAgainOnlyAfterACellsMoveOrARebuildAndWritesTheWallsCells) {
  GridObstacles grid(wall_at_x(60), 2.0, 16);
  std::vector<MovingCircle> obs{{{10.0, 10.0}, 0.3, {0, 0}}};  // One circle of the map's.
  obs.reserve(1 + grid.max_cells());
  const auto capacity = obs.capacity();
  grid.update({2.5, 2.5}, obs, 1);
  ASSERT_GT(obs.size(), 1U);
  for (std::size_t i = 1; i < obs.size(); ++i) {
    EXPECT_NEAR(obs[i].center.x(), 60 * 0.05 + 0.025, 1e-9) << "a cell of the wall";
    EXPECT_NEAR(obs[i].radius_m, 0.05 * std::sqrt(0.5), 1e-12);
  }
  EXPECT_EQ(obs[0].radius_m, 0.3) << "the map's circle is kept";
  const std::size_t n = obs.size();
  grid.update({2.52, 2.5}, obs, 1);  // 2 cm: less than a cell.
  EXPECT_EQ(grid.searches(), 1U);
  EXPECT_EQ(obs.size(), n);
  grid.update({2.56, 2.5}, obs, 1);  // 6 cm from the last search.
  EXPECT_EQ(grid.searches(), 2U);
  obs.resize(1);  // The session rebuilt its list.
  grid.update({2.56, 2.5}, obs, 1);
  EXPECT_EQ(grid.searches(), 3U);
  EXPECT_GT(obs.size(), 1U);
  EXPECT_EQ(obs.capacity(), capacity) << "no allocation";
}

}  // namespace
}  // namespace conav::guidance
