#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "server/core/geometry/map.h"
#include "server/core/geometry/pose2.h"

namespace conav::geometry {

/// An occupancy grid as nav_msgs/OccupancyGrid lays it out: `width` x `height` cells of
/// `resolution_m`, row-major from cell (0, 0), whose outer corner is at `origin` (a pose in
/// the map: the grid may be turned); x along the grid's rows, y across them (so the first row
/// is the map's bottom, the opposite of an image's).
///
/// Cells hold occupancy in percent, 0 free to 100 occupied, and kUnknown (nav_msgs' -1) for
/// unknown. A cell blocks the robot when it is occupied (100), or when it is unknown or in
/// between (1-99: a map_server "scale" or "raw" map's uncertain cells) and the map does not
/// say `unknown_free`. Outside the grid counts as unknown.
struct OccupancyGrid {
  static constexpr std::uint8_t kUnknown = 255;
  static constexpr std::uint8_t kOccupied = 100;

  std::uint32_t width = 0, height = 0;
  double resolution_m = 0.0;
  Pose2 origin;
  std::vector<std::uint8_t> cells;  ///< width * height, row-major; 0-100 or kUnknown.
  bool unknown_free = false;

  bool blocks(std::uint8_t v) const { return v == kOccupied || (v != 0 && !unknown_free); }
  /// Cell (x, y)'s index in `cells`.
  std::size_t index(std::uint32_t x, std::uint32_t y) const {
    return static_cast<std::size_t>(y) * width + x;
  }
  /// A point of the map in the grid's frame (metres from its outer corner along its axes).
  Eigen::Vector2d to_grid(const Eigen::Vector2d& p) const;
  /// A point of the grid's frame in the map.
  Eigen::Vector2d to_map(const Eigen::Vector2d& q) const;
  /// The centre of cell (x, y) in the map.
  Eigen::Vector2d centre(std::uint32_t x, std::uint32_t y) const {
    return to_map({(x + 0.5) * resolution_m, (y + 0.5) * resolution_m});
  }
  /// The axis-aligned rectangle of the map the grid covers (turned grids: its bounding box).
  Bounds extent() const;
};

/// The most cells a grid may have: 4,096 x 4,096 (a 204 m square at 0.05 m); its distance
/// field takes 4 bytes a cell.
inline constexpr std::uint64_t kMaxGridCells = 4096ULL * 4096ULL;

/// width * height, checked against kMaxGridCells before anything of that size is allocated.
/// @throws std::invalid_argument "map: grid of W x H = N cells is past the limit ...".
std::uint64_t checked_grid_cells(std::uint32_t width, std::uint32_t height);

/// Checks that a grid can be used: a size within kMaxGridCells, width * height cells, each
/// 0-100 or kUnknown, a finite resolution in [0.001, 10] m and a finite origin.
/// @throws std::invalid_argument "map: grid ..." naming the field and its value.
void validate_grid(const OccupancyGrid& grid);

}  // namespace conav::geometry
