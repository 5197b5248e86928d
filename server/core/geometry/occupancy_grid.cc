#include "server/core/geometry/occupancy_grid.h"

#include <algorithm>
#include <cmath>

#include "server/core/common/check.h"

namespace conav::geometry {

Eigen::Vector2d OccupancyGrid::to_grid(const Eigen::Vector2d& p) const {
  const double c = std::cos(origin.theta), s = std::sin(origin.theta);
  const Eigen::Vector2d d = p - origin.position();
  return {c * d.x() + s * d.y(), -s * d.x() + c * d.y()};
}

Eigen::Vector2d OccupancyGrid::to_map(const Eigen::Vector2d& q) const {
  const double c = std::cos(origin.theta), s = std::sin(origin.theta);
  return origin.position() + Eigen::Vector2d(c * q.x() - s * q.y(), s * q.x() + c * q.y());
}

Bounds OccupancyGrid::extent() const {
  const double w = width * resolution_m, h = height * resolution_m;
  Bounds b{1e300, 1e300, -1e300, -1e300};
  for (const Eigen::Vector2d& q : {Eigen::Vector2d(0, 0), Eigen::Vector2d(w, 0),
                                   Eigen::Vector2d(0, h), Eigen::Vector2d(w, h)}) {
    const Eigen::Vector2d p = to_map(q);
    b.x_min = std::min(b.x_min, p.x());
    b.y_min = std::min(b.y_min, p.y());
    b.x_max = std::max(b.x_max, p.x());
    b.y_max = std::max(b.y_max, p.y());
  }
  return b;
}

std::uint64_t checked_grid_cells(std::uint32_t width, std::uint32_t height) {
  const std::uint64_t n = static_cast<std::uint64_t>(width) * height;
  CONAV_THROW_UNLESS(n <= kMaxGridCells, "map: grid of " << width << " x " << height << " = " << n
                                                         << " cells is past the limit of "
                                                         << kMaxGridCells << " cells");
  return n;
}

void validate_grid(const OccupancyGrid& g) {
  CONAV_THROW_UNLESS(
      g.width > 0 && g.height > 0,
      "map: grid width and height must be positive, got " << g.width << " x " << g.height);
  const std::uint64_t n = checked_grid_cells(g.width, g.height);
  CONAV_THROW_UNLESS(g.cells.size() == n, "map: grid has " << g.cells.size() << " cells, but "
                                                           << g.width << " x " << g.height
                                                           << " needs " << n);
  CONAV_THROW_UNLESS(
      std::isfinite(g.resolution_m) && g.resolution_m >= 0.001 && g.resolution_m <= 10.0,
      "map: grid resolution must be in [0.001, 10] m, got " << g.resolution_m);
  CONAV_THROW_UNLESS(g.origin.is_finite(), "map: grid origin must be finite, got ["
                                               << g.origin.x << ", " << g.origin.y << ", "
                                               << g.origin.theta << "]");
  const auto bad = std::find_if(g.cells.begin(), g.cells.end(), [](std::uint8_t v) {
    return v > OccupancyGrid::kOccupied && v != OccupancyGrid::kUnknown;
  });
  if (bad != g.cells.end()) {
    const auto i = static_cast<std::size_t>(bad - g.cells.begin());
    CONAV_THROW_UNLESS(false, "map: grid cell (" << i % g.width << ", " << i / g.width << ") holds "
                                                 << int{*bad}
                                                 << "; cells are 0-100 or 255 (unknown)");
  }
}

}  // namespace conav::geometry
