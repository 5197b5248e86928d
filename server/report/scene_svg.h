#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "server/core/geometry/map.h"
#include "server/core/geometry/pose2.h"

namespace conav::report {

/// What a figure of a session shows, whoever drew it: conav-sim from its own tree, conav-mock
/// from GetTree, conav-ctl from Watch snapshots. Each part is optional (empty: not drawn).
struct Scene {
  geometry::Map map;
  double ring_m = 0.0;  ///< A ring this far outside each obstacle (the clearance); 0: none.
  std::vector<std::vector<geometry::Pose2>> tree_edges;  ///< Child -> parent trajectories.
  std::vector<geometry::Pose2> path;                     ///< The suggested path.
  std::vector<geometry::Pose2> track;                    ///< Where the robot went.
  std::optional<Eigen::Vector2d> start;
  std::optional<Eigen::Vector2d> goal;
  /// The CBF's buffer (m^2): when > 0, each ring is its h = 0 circle, sqrt(r^2 + d_safe),
  /// instead of ring_m outside.
  double d_safe_m2 = 0.0;
};

/// The seed's Fig. 5a style, about 700 px across: the bounds, obstacles (grey) with their
/// rings (red), the tree's edges (thin blue), the path (dashed black), the robot's track
/// (green), the start x(t0) (blue dot) and the goal x_f (red x).
std::string scene_svg(const Scene& scene);

}  // namespace conav::report
