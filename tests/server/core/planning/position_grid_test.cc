#include "server/core/planning/position_grid.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace conav::planning {
namespace {

using Neighbour = PositionGrid::Neighbour;

/// The oracle: every node's distance, sorted.
std::vector<Neighbour> brute(const std::vector<std::pair<double, double>>& pts, double x,
                             double y) {
  std::vector<Neighbour> all;
  for (NodeId id = 0; id < pts.size(); ++id) {
    const double dx = x - pts[id].first, dy = y - pts[id].second;
    all.emplace_back(std::sqrt(dx * dx + dy * dy), id);
  }
  std::sort(all.begin(), all.end());
  return all;
}

TEST(PositionGridTest, AnswersAsTheBruteForceScanDoesInsideAndOutsideTheBounds) {
  const geometry::Bounds bounds{0.0, 0.0, 10.0, 6.0};
  PositionGrid grid(bounds, 0.5);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(0.0, 10.0), uy(0.0, 6.0), q(-2.0, 12.0);
  std::vector<std::pair<double, double>> pts;
  std::vector<Neighbour> out;
  for (int n = 0; n < 600; ++n) {
    pts.emplace_back(ux(rng), uy(rng));
    // Some clustered, some at the very edges.
    if (n % 50 == 0) pts.back() = {10.0, 6.0};
    if (n % 70 == 0) pts.back() = {0.0, 3.0};
    grid.add(static_cast<NodeId>(n), pts.back().first, pts.back().second);
    if (n % 20 != 0) continue;
    for (int k = 0; k < 20; ++k) {
      const double x = q(rng), y = q(rng);
      const std::vector<Neighbour> all = brute(pts, x, y);
      for (std::size_t kk : {std::size_t{1}, std::size_t{10}, std::size_t{700}}) {
        grid.nearest_k(x, y, kk, out);
        const std::vector<Neighbour> expect(all.begin(), all.begin() + std::min(kk, all.size()));
        ASSERT_EQ(out, expect) << "k = " << kk << " at (" << x << ", " << y << ")";
      }
      for (double r : {0.0, 0.3, 1.9, 2.5, 30.0}) {
        grid.nearest_r(x, y, r, out);
        std::sort(out.begin(), out.end());  // In no particular order.
        std::vector<Neighbour> expect;
        for (const Neighbour& a : all) {
          if (a.first <= r) expect.push_back(a);
        }
        ASSERT_EQ(out, expect) << "r = " << r;
      }
    }
  }
  EXPECT_EQ(grid.size(), 600u);
  // Far and enormous queries stay defined (the cell index is clamped before the cast).
  grid.nearest_r(5.0, 3.0, 1e300, out);
  EXPECT_EQ(out.size(), 600u);
  grid.nearest_r(1e300, -1e300, 1.0, out);
  EXPECT_TRUE(out.empty());
  grid.nearest_k(-1e300, 1.0, 3, out);
  EXPECT_EQ(out.size(), 3u);
  grid.clear();
  grid.nearest_k(1.0, 1.0, 5, out);
  EXPECT_TRUE(out.empty());
  EXPECT_THROW(PositionGrid(bounds, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace conav::planning
