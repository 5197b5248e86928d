#pragma once

#include <span>

#include <Eigen/Core>

#include "server/core/guidance/obstacle.h"
#include "server/core/guidance/tree_path.h"
#include "server/core/planning/tree.h"

namespace conav::guidance {

/// How a path is judged blocked by obstacles the planner did not know (README, "A path around
/// what the laser sees").
struct RerouteParams {
  /// A path point is blocked when it lies within an obstacle's ring: sqrt(r^2 + d_safe), the
  /// CBF's zero level, plus `extra_ring_m` (the look-ahead model's l).
  double d_safe_m2 = 0.5;
  double robot_radius_m = 0.0;  ///< Counted with every obstacle's radius, as the CBF's.
  double extra_ring_m = 0.0;
  double horizon_m = 3.0;   ///< How far ahead along a path blocking is looked for.
  double reach_m = 1.5;     ///< A new branch starts at a node at most this far from x.
  double moving_mps = 0.2;  ///< Obstacles faster than this pass by: the CBF's business.
};

/// The best branch around the blocking obstacles: a node within reach_m of `x`, the straight
/// line from x to it and its path to the root for horizon_m + reach_m clear of every ring, with the
/// least |x - node| + cost(node); kNoNode when none is. Linear in the tree.
planning::NodeId branch_around(const planning::Tree& tree, const Eigen::Vector2d& x,
                               std::span<const MovingCircle> obstacles, const RerouteParams& p);

/// True when the branch from `node` to the root, for horizon_m + reach_m of its length, enters
/// a ring.
bool branch_blocked(const planning::Tree& tree, planning::NodeId node,
                    std::span<const MovingCircle> obstacles, const RerouteParams& p);

/// True when the path `path`, from its point `from` on, for horizon_m, enters a ring.
bool path_ahead_blocked(const TreePath& path, std::size_t from,
                        std::span<const MovingCircle> obstacles, const RerouteParams& p);

}  // namespace conav::guidance
