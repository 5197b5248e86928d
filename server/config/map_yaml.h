#pragma once

#include <optional>
#include <string>
#include <vector>

#include "server/core/geometry/map.h"
#include "server/core/geometry/pose2.h"
#include "server/core/sensing/shuttling_circle.h"

namespace conav::config {

/// A map file: a map, and optionally the start and goal of a scenario on it.
///
///   name: my-room                 # optional
///   bounds: [0, 0, 10, 10]        # x_min, y_min, x_max, y_max (m)
///   obstacles:                    # circles: centre (m) and radius (m)
///     - {x: 3.0, y: 5.2, r: 0.7}
///   start: [1.0, 5.0, 0.0]        # optional: x (m), y (m), theta (rad)
///   goal: [9.0, 5.0, 0.0]         # optional
///   moving_obstacles:             # worlds only (conav-sim-robot --world): circles that
///     - {x: 5, y: 3, r: 0.3, vx: 0, vy: 0.5, span_m: 2}  # shuttle span_m along v and back
///
/// or a map_server map (a SLAM map: docs/maps.md), which may carry the keys above too
/// (`obstacles` are circles on the grid; `bounds` default to the grid's extent):
///
///   image: office.pgm             # relative to the YAML's folder; PGM (P5, P2) or PNG
///   resolution: 0.05              # m a cell
///   origin: [-1.0, -2.0, 0.0]     # the image's bottom-left corner: x, y, yaw
///   occupied_thresh: 0.65         # optional, as map_server
///   free_thresh: 0.25             # optional
///   negate: 0                     # optional
///   mode: trinary                 # optional: trinary, scale or raw
///   unknown: occupied             # optional, conav's: unknown cells block (or: free)
struct MapDocument {
  std::string name;
  geometry::Map map;
  std::optional<geometry::Pose2> start;
  std::optional<geometry::Pose2> goal;
  std::vector<sensing::ShuttlingCircle> moving_obstacles;
};

/// Parses a map document from YAML text. `source` names it in messages (a file name); an
/// image is read from `base_dir` (the YAML's folder) unless its path is absolute. Unknown keys
/// are errors (they are usually typos). The map is validated (validate_map), a grid's
/// distance field built.
/// @throws std::invalid_argument "SOURCE: what is wrong" for malformed YAML, a document that is
///   not a map, missing or mistyped fields, invalid values, and an image that cannot be used.
MapDocument parse_map_yaml(const std::string& text, const std::string& source,
                           const std::string& base_dir = "");

/// Reads and parses a planning map file (`--map`): one with moving_obstacles is refused, since
/// a planner's map is static (the robot's laser reports what moves).
/// @throws std::invalid_argument as parse_map_yaml, or when the file cannot be read.
MapDocument load_map_file(const std::string& path);

/// Reads and parses a simulated world (`conav-sim-robot --world`): a map file that may hold
/// moving_obstacles.
/// @throws std::invalid_argument as parse_map_yaml, or when the file cannot be read.
MapDocument load_world_file(const std::string& path);

}  // namespace conav::config
