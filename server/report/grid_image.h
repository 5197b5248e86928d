#pragma once

#include <string>

#include "server/core/geometry/occupancy_grid.h"

namespace conav::report {

/// The longest side, in pixels, of a grid's picture: larger grids are shrunk by whole
/// factors, each pixel the most occupied of the cells it covers (a wall never disappears).
inline constexpr std::uint32_t kMaxGridImagePx = 1600;

/// A grid as a PNG for drawings, as a data: URI: occupied cells black, unknown ones grey,
/// cells in between darker with occupancy, free cells transparent (what is under them shows);
/// the image's top row the grid's last, as map_server's.
std::string grid_png_data_uri(const geometry::OccupancyGrid& grid);

}  // namespace conav::report
