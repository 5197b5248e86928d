#pragma once

#include <optional>
#include <string>

#include "server/core/geometry/map.h"
#include "server/core/geometry/pose2.h"

namespace conav::config {

/// A map file: a map, and optionally the start and goal of a scenario on it.
///
///   name: my-room                 # optional
///   bounds: [0, 0, 10, 10]        # x_min, y_min, x_max, y_max (m)
///   obstacles:                    # circles: centre (m) and radius (m)
///     - {x: 3.0, y: 5.2, r: 0.7}
///   start: [1.0, 5.0, 0.0]        # optional: x (m), y (m), theta (rad)
///   goal: [9.0, 5.0, 0.0]         # optional
struct MapDocument {
  std::string name;
  geometry::Map map;
  std::optional<geometry::Pose2> start;
  std::optional<geometry::Pose2> goal;
};

/// Parses a map document from YAML text. `source` names it in messages (a file name).
/// Unknown keys are errors (they are usually typos). The map is validated (validate_map).
/// @throws std::invalid_argument "SOURCE: what is wrong" for malformed YAML, a document that is
///   not a map, missing or mistyped fields, and invalid values.
MapDocument parse_map_yaml(const std::string& text, const std::string& source);

/// Reads and parses a map file.
/// @throws std::invalid_argument as parse_map_yaml, or when the file cannot be read.
MapDocument load_map_file(const std::string& path);

}  // namespace conav::config
