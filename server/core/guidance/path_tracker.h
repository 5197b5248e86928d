#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "server/core/guidance/path_reroute.h"
#include "server/core/guidance/tree_path.h"
#include "server/core/planning/planned_tree.h"

namespace conav::guidance {

/// Algorithm 3 on the tree's edge-point index: the node whose edge passes nearest to `x`, if
/// that edge comes strictly closer than `d_curr_m`; otherwise kNoNode ("no closer branch: keep
/// the current path"). Logarithmic in the number of edge points.
///
/// Strictly closer, as the seed's text says ("no paths in T that are closer to the robot than
/// d_curr"); its pseudo-code's `d <= d_curr` would also accept the current path's own edges
/// and branches that merely join it at the nearest point, at exactly d_curr, and report them
/// as new paths.
planning::NodeId find_new_branch(const planning::PlannedTree& tree, const Eigen::Vector2d& x,
                                 double d_curr_m);

/// Algorithm 3's loop (lines 2-11) as a scan of every edge of the tree, with the same strict
/// comparison (ties keep the lowest id). Linear in the tree: the test oracle and benchmark
/// baseline.
planning::NodeId find_new_branch_by_scan(const planning::Tree& tree, const Eigen::Vector2d& x,
                                         double d_curr_m);

/// Where Algorithm 2 put the temporary goal.
struct TempGoal {
  Eigen::Vector2d point_m = Eigen::Vector2d::Zero();
  double distance_to_path_m = 0.0;               ///< d_path, before any path switch.
  bool new_path = false;                         ///< Algorithm 3 replaced P this step.
  planning::NodeId path_id = planning::kNoNode;  ///< First node of the current P.
  std::size_t nearest_index = 0;                 ///< i_near on the (possibly new) P.
};

/// Algorithm 2 (getTempGoal) over a shared, immutable tree: keeps the suggested path P, the
/// lookahead c (polyline points) and the rejection distance d_max. Starts on the planner's
/// path from x(t0). Allocates nothing per update.
///
/// One deviation from the seed, for paths that pass near themselves: i_near and d_path are
/// taken over the part of P not yet travelled (indices from the last i_near on; all of P
/// again after a new path or reset()). With the seed's argmin over all of P, a path that
/// loops back past its own start (the steering law turning a robot that starts facing away
/// from its route) pulls the temp goal back round the loop each time the robot passes, and
/// the robot circles for ever; we saw it in 2 % of random trials.
class PathTracker {
 public:
  /// Starts on the branch from `first_node`, or on the planner's path from x(t0) when it is
  /// kNoNode (a session joining a shared tree starts on the branch it enters the tree at).
  /// @throws std::invalid_argument when the tree is null, has no such branch, or d_max <= 0.
  PathTracker(std::shared_ptr<const planning::PlannedTree> tree, std::size_t lookahead_points,
              double d_max_m, planning::NodeId first_node = planning::kNoNode);

  /// One call per guidance step.
  TempGoal update(const Eigen::Vector2d& x);

  /// Back to the path it started on.
  void reset();

  /// The robot's pose jumped (a relocalization): keeps P, but forgets how far along it the
  /// robot had come, so the next update() finds i_near over all of P again (and Algorithm 3
  /// may offer a closer branch). The progress made at the old pose would otherwise hold the
  /// temporary goal ahead of a robot now set back, or behind one set forward.
  void relocalized() { progress_ = 0; }

  /// When P ahead of x is blocked by an obstacle the planner did not know (path_ahead_blocked),
  /// takes the best branch around it (branch_around) as P. Returns true when P changed (the
  /// pilot gets a new path, as after Algorithm 3). Linear in the tree and allocation-free:
  /// call it when the obstacles change (each laser scan), not every guidance step. Until the
  /// next call, Algorithm 3 in update() takes no branch these obstacles block (it would take
  /// the pilot straight back to the blocked path, which is nearest).
  bool reroute(const Eigen::Vector2d& x, std::span<const MovingCircle> obstacles,
               const RerouteParams& params);

  const TreePath& path() const { return path_; }
  const planning::PlannedTree& tree() const { return *tree_; }

 private:
  std::shared_ptr<const planning::PlannedTree> tree_;
  std::size_t lookahead_;
  double d_max_m_;
  TreePath path_;
  planning::NodeId first_node_;
  std::size_t progress_ = 0;            ///< The last i_near on the current path.
  std::vector<MovingCircle> blocking_;  ///< reroute()'s obstacles, for update()'s veto.
  RerouteParams reroute_params_;
};

}  // namespace conav::guidance
