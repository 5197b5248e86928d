#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "server/core/geometry/map.h"
#include "server/core/geometry/occupancy_grid.h"
#include "server/core/geometry/pose2.h"

namespace conav::sensing {

/// A forward camera on a simulated robot: a pinhole looking along the robot's heading, level,
/// at `height_m` above the floor.
struct CameraModel {
  int width = 320;
  int height = 240;
  double hfov_rad = 1.2;  ///< About a webcam's 69 degrees.
  double height_m = 0.25;
  double obstacle_height_m = 0.5;  ///< How tall circles stand (the study's people, boxes).
  double wall_height_m = 1.2;      ///< The room's walls and a grid's blocking cells.
  double max_range_m = 30.0;
};

/// An 8-bit RGB image, row-major from its top row.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< width * height * 3.
  std::uint8_t* at(int x, int y) {
    return rgb.data() + 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + x);
  }
  const std::uint8_t* at(int x, int y) const {
    return rgb.data() + 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + x);
  }
};

/// What the camera at `camera_in_map` sees of the world the laser sees (circles, the room's
/// walls, a grid's blocking cells): a ray per column, as in a ray-casting game, the nearest
/// hit standing on the floor, its colour by kind (walls grey, grid cells brown, circles red)
/// and darker with distance; floor below the horizon, sky above.
/// @throws std::invalid_argument for a model out of range (at least 256 x 64 pixels, so the
///   time strip fits; a field of view in (0, pi)).
RgbImage render_camera(std::span<const geometry::Circle> circles, const geometry::Bounds& walls,
                       const geometry::Pose2& camera_in_map, const CameraModel& model,
                       const geometry::OccupancyGrid* grid = nullptr);

/// The capture time painted into the image's top-left corner as a machine-readable strip, so
/// that whoever shows the frame can tell when it was taken from its pixels: 4 rows of 32
/// black-or-white blocks of 8 x 8 pixels (aligned to JPEG's blocks, so compression keeps them
/// legible): rows 1-2 the 64 bits of `stamp_us`, most significant first, rows 3-4 their
/// complement (a misread is found, not believed).
inline constexpr int kStripBlockPx = 8;
inline constexpr int kStripWidthPx = 32 * kStripBlockPx;
inline constexpr int kStripHeightPx = 4 * kStripBlockPx;
void paint_time_strip(RgbImage& image, std::uint64_t stamp_us);
/// The stamp painted by paint_time_strip, read from the middle of each block; nothing when
/// the strip is not there or a bit and its complement disagree.
std::optional<std::uint64_t> read_time_strip(const RgbImage& image);

}  // namespace conav::sensing
