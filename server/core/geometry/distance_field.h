#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "server/core/geometry/occupancy_grid.h"

namespace conav::geometry {

/// The exact Euclidean distance transform of a grid's blocking cells (Felzenszwalb and
/// Huttenlocher, "Distance Transforms of Sampled Functions", 2012: two passes of the 1-D
/// lower envelope of parabolas, O(cells)), kept as each cell's nearest blocking cell (4 bytes
/// a cell): from it both the distance and the direction to the wall come. Built once per map
/// and shared (read-only) by every session, tree and checker on it.
class DistanceField {
 public:
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

  /// @throws std::invalid_argument for a grid validate_grid refuses.
  explicit DistanceField(OccupancyGrid grid);

  const OccupancyGrid& grid() const { return grid_; }
  /// A lower bound on the distance from `p` (map frame, m) to the nearest blocking cell's
  /// square, negative inside one; outside the grid counts as blocking unless the map says
  /// unknown_free. +infinity when nothing blocks. The bound is within resolution * sqrt(2)
  /// of the true distance (at a cell's centre within resolution / sqrt(2)): the exact
  /// transform between cell centres, less p's offset from its cell's centre, less half a
  /// cell's diagonal.
  double clearance_m(const Eigen::Vector2d& p) const;
  /// The nearest blocking cell to cell (x, y), as an index into grid().cells, or kNone.
  std::uint32_t nearest(std::uint32_t x, std::uint32_t y) const {
    return nearest_[grid_.index(x, y)];
  }
  /// Up to `out.size()` blocking cells near `p` within `range_m`, one for each of as many
  /// equal sectors around p (the nearest found in it), as their centres in the map: what
  /// the CBF is given as obstacles of radius cell_radius_m(). Returns how many it wrote.
  /// Allocates nothing.
  std::size_t nearby_cells(const Eigen::Vector2d& p, double range_m,
                           std::span<Eigen::Vector2d> out) const;
  /// Half a cell's diagonal: a circle of it about a cell's centre covers the cell.
  double cell_radius_m() const { return grid_.resolution_m * 0.7071067811865476; }
  /// What the field and its grid hold (for the tree cache's budget).
  std::size_t bytes() const;

 private:
  /// A point of the map in the grid's frame, in cells (its turn's cosine and sine kept).
  Eigen::Vector2d to_cells(const Eigen::Vector2d& p) const;

  OccupancyGrid grid_;
  double cos_, sin_;
  std::vector<std::uint32_t> nearest_;  ///< Per cell, its nearest blocking cell (or kNone).
};

}  // namespace conav::geometry
