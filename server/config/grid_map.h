#pragma once

#include <string>
#include <vector>

#include "server/config/map_image.h"
#include "server/core/geometry/occupancy_grid.h"

namespace conav::config {

/// The keys of a map_server YAML (nav2_map_server's map_io, ROS 1's map_server), and
/// conav's `unknown: free`.
struct MapServerFields {
  enum class Mode { kTrinary, kScale, kRaw };
  std::string image;  ///< As written (relative to the YAML's folder unless absolute).
  double resolution_m = 0.0;
  geometry::Pose2 origin;  ///< [x, y, yaw]: the pose of the image's bottom-left corner.
  double occupied_thresh = 0.65;
  double free_thresh = 0.25;
  bool negate = false;
  Mode mode = Mode::kTrinary;
  bool unknown_free = false;
};

/// The grid map_server makes of `image`: each pixel's shade (the mean of its channels) gives
/// p = (255 - shade) / 255 (negate: shade / 255); trinary: p > occupied_thresh is occupied
/// (100), p < free_thresh free (0), else unknown; scale: the same, with the cells between
/// 1-99 by where p lies between the thresholds; raw: the shade is the value (0-100, 255
/// unknown). The image's top row is the grid's last.
/// @throws std::invalid_argument "SOURCE: FIELD ..." for thresholds outside [0, 1],
///   free_thresh >= occupied_thresh, a raw pixel that is no occupancy, or a grid that
///   validate_grid refuses.
geometry::OccupancyGrid grid_from_image(const MapImage& image, const MapServerFields& fields,
                                        const std::string& source);

/// Writes a grid map as a map_server pair, YAML and PGM, that map_server loads back as its
/// grid unchanged: trinary (occupied 0, free 254, unknown 205) when every cell is 0, 100 or
/// unknown, raw otherwise; with conav's `unknown: free` when the grid says so, the map's
/// `obstacles` (circles on the grid, which map_server ignores) and its `bounds` when they
/// are not the grid's extent.
/// @throws std::invalid_argument for a map without a grid; std::runtime_error naming a file
///   that cannot be written.
void write_map_server(const geometry::Map& map, const std::string& name,
                      const std::string& yaml_path, const std::string& pgm_path);

}  // namespace conav::config
