// The simulated laser on an occupancy grid: the cell walk against a fine sampling of the ray.
#include "server/core/sensing/scan_simulator.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "server/core/sensing/map_returns.h"
#include "server/core/sensing/scan_circles.h"

namespace conav::sensing {
namespace {

/// A 4 x 3 m grid at 0.05 m, turned 0.5 rad about its corner at (1, 2), a tenth of its cells
/// occupied at random, some unknown.
geometry::OccupancyGrid random_grid(std::mt19937_64& rng) {
  geometry::OccupancyGrid g;
  g.width = 80;
  g.height = 60;
  g.resolution_m = 0.05;
  g.origin = {1.0, 2.0, 0.5};
  std::uniform_real_distribution<double> u(0.0, 1.0);
  g.cells.resize(std::size_t{80} * 60);
  for (auto& c : g.cells) {
    const double r = u(rng);
    c = r < 0.08  ? geometry::OccupancyGrid::kOccupied
        : r < 0.1 ? geometry::OccupancyGrid::kUnknown
                  : std::uint8_t{0};
  }
  return g;
}

/// A free `width` x `height` grid at 0.05 m with the cells `fill` says occupied.
template <class Fill>
geometry::OccupancyGrid drawn_grid(std::uint32_t width, std::uint32_t height, Fill fill) {
  geometry::OccupancyGrid g;
  g.width = width;
  g.height = height;
  g.resolution_m = 0.05;
  g.cells.assign(std::size_t{width} * height, 0);
  for (std::uint32_t y = 0; y < height; ++y) {
    for (std::uint32_t x = 0; x < width; ++x) {
      if (fill(x, y)) g.cells[g.index(x, y)] = geometry::OccupancyGrid::kOccupied;
    }
  }
  return g;
}

/// The oracle: the first of points 0.1 mm apart along the ray that lies in a blocking cell.
double sampled(const geometry::OccupancyGrid& g, const Eigen::Vector2d& o, const Eigen::Vector2d& d,
               double max_m) {
  for (double t = 0.0; t <= max_m; t += 1e-4) {
    const Eigen::Vector2d q = g.to_grid(o + t * d) / g.resolution_m;
    const double x = std::floor(q.x()), y = std::floor(q.y());
    if (x < 0 || y < 0 || x >= g.width || y >= g.height) continue;
    if (g.blocks(g.cells[g.index(static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y))])) {
      return t;
    }
  }
  return std::numeric_limits<double>::infinity();
}

TEST(RayGridTest, TheCellWalkFindsTheFirstBlockingCellASampledRayFinds) {
  std::mt19937_64 rng(3);
  const geometry::OccupancyGrid g = random_grid(rng);
  std::uniform_real_distribution<double> in_x(0.0, 4.0), in_y(0.0, 3.0), a(-3.2, 3.2);
  int hits = 0;
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector2d o = g.to_map({in_x(rng), in_y(rng)});
    const double angle = a(rng);
    const Eigen::Vector2d d(std::cos(angle), std::sin(angle));
    const double walked = ray_grid(g, o, d, 5.0), oracle = sampled(g, o, d, 5.0);
    if (std::isinf(oracle)) {
      EXPECT_TRUE(std::isinf(walked)) << "ray " << i;
      continue;
    }
    ++hits;
    EXPECT_NEAR(walked, oracle, 2e-4) << "ray " << i;
  }
  EXPECT_GT(hits, 200) << "most rays hit something in a tenth-blocked grid";
}

TEST(RayGridTest, UnknownCellsBlockUnlessTheMapSaysUnknownIsFree) {
  geometry::OccupancyGrid g;
  g.width = 40;
  g.height = 1;
  g.resolution_m = 0.1;
  g.cells.assign(40, 0);
  g.cells[20] = geometry::OccupancyGrid::kUnknown;
  g.cells[30] = geometry::OccupancyGrid::kOccupied;
  const Eigen::Vector2d o(0.55, 0.05), east(1.0, 0.0);
  EXPECT_NEAR(ray_grid(g, o, east, 10.0), 2.0 - 0.55, 1e-9);
  g.unknown_free = true;
  EXPECT_NEAR(ray_grid(g, o, east, 10.0), 3.0 - 0.55, 1e-9);
  EXPECT_TRUE(std::isinf(ray_grid(g, o, east, 2.0))) << "past the range: no return";
  EXPECT_TRUE(std::isinf(ray_grid(g, o, -east, 10.0))) << "off the grid blocks nothing";
  EXPECT_EQ(ray_grid(g, {3.05, 0.05}, east, 10.0), 0.0) << "from inside a wall";
}

TEST(SimulateScanTest, AGridRoomsWallsComeBackAsRangesAndNotAsCircles) {
  // A 6 x 4 m room drawn as a 0.05 m grid: walls one cell thick around it, in a larger
  // rectangle of bounds (which the laser must not reach).
  const geometry::OccupancyGrid g = drawn_grid(120, 80, [](std::uint32_t x, std::uint32_t y) {
    return x == 0 || x == 119 || y == 0 || y == 79;
  });
  std::mt19937_64 rng(1);
  LaserModel model;
  model.range_noise_m = 0.0;
  const geometry::Pose2 laser{2.0, 1.0, 0.3};
  const LaserScan scan = simulate_scan({}, {-50, -50, 50, 50}, laser, model, rng, &g);
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double a = laser.theta + scan.angle_min_rad + i * scan.angle_increment_rad;
    const double c = std::cos(a), s = std::sin(a);
    // To the walls' inner faces: x = 0.05 and 5.95, y = 0.05 and 3.95.
    double t = INFINITY;
    if (c > 0) t = std::min(t, (5.95 - 2.0) / c);
    if (c < 0) t = std::min(t, (0.05 - 2.0) / c);
    if (s > 0) t = std::min(t, (3.95 - 1.0) / s);
    if (s < 0) t = std::min(t, (0.05 - 1.0) / s);
    ASSERT_NEAR(scan.ranges_m[i], t, 1e-4) << "beam " << i;
  }
  EXPECT_TRUE(scan_circles(scan, laser, ScanCircleParams{}).empty());
}

// Breaking it looks like: a door jamb's corner or a desk coming back as a sensed circle (the
// scan unmasked), or a person by the wall masked with it.
TEST(MaskMapReturnsTest, TheMapsWallsAreMaskedAndAPersonByTheWallIsNot) {
  // A corridor 2 m wide (walls y < 0.05 and y > 1.95) with a wall end (a door jamb) at
  // x = 3.0-3.15 reaching from the upper wall down to y = 1.2, and a desk (x = 5.0-5.8,
  // y = 1.0-1.4).
  const geometry::OccupancyGrid g = drawn_grid(120, 40, [](std::uint32_t x, std::uint32_t y) {
    const bool walls = y == 0 || y == 39;
    const bool jamb = y >= 24 && x >= 60 && x < 63;
    const bool desk = y >= 20 && y < 28 && x >= 100 && x < 116;
    return walls || jamb || desk;
  });
  const geometry::DistanceField field(g);
  const geometry::Circle person{{2.5, 0.35}, 0.25};  // 0.05 m from the lower wall.
  std::mt19937_64 rng(2);
  const geometry::Pose2 laser{1.0, 0.5, 0.0};  // It sees two sides of the desk.
  const std::vector<geometry::Circle> people{person};
  LaserScan unmasked = simulate_scan(people, {-1, -1, 7, 3}, laser, LaserModel{}, rng, &g);
  LaserScan scan = unmasked;
  const std::size_t masked = mask_map_returns(scan, laser, field);
  EXPECT_GT(masked, 100U) << "most beams end on a wall";
  const std::vector<geometry::Circle> seen = scan_circles(scan, laser, ScanCircleParams{});
  ASSERT_EQ(seen.size(), 1U) << "the person, and nothing of the walls";
  EXPECT_LT((seen[0].center - person.center).norm(), 0.08);
  // The control: unmasked, the desk's corner is a circle too.
  EXPECT_GT(scan_circles(unmasked, laser, ScanCircleParams{}).size(), 1U);
}

}  // namespace
}  // namespace conav::sensing
