#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "server/core/geometry/map.h"
#include "server/core/geometry/pose2.h"

namespace conav::geometry {

/// A planning problem: a map, the robot's start pose x(t0) and the common goal x_f.
struct Scenario {
  std::string name;
  Map map;
  Pose2 start;
  Pose2 goal;
};

/// Checks the map (validate_map) and that start and goal are finite, inside the bounds by at
/// least `clearance_m`, and at least `clearance_m` from every obstacle's boundary.
/// @throws std::invalid_argument naming the pose, the obstacle and the distances.
void validate_scenario(const Scenario& scenario, double clearance_m);

/// Names of the built-in scenarios, in a stable order.
std::vector<std::string> builtin_scenario_names();

/// A built-in scenario:
///  * "default": a 10 m x 10 m room with nine circular obstacles, start and goal on opposite
///    sides (the seed's simulation set-up).
///  * "trap": a concave cup of obstacles between start and goal, open toward the start, where
///    a CLF-CBF controller driving straight at the goal stops in a local minimum (seed Fig. 2).
/// @throws std::invalid_argument for an unknown name, listing the known ones.
Scenario builtin_scenario(std::string_view name);

}  // namespace conav::geometry
