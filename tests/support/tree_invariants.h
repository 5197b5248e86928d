#pragma once

#include <string>
#include <vector>

#include "server/core/geometry/scenario.h"
#include "server/core/planning/planner_params.h"
#include "server/core/planning/tree.h"

namespace conav::testing {

/// One node as the checker sees it, so the same checks run on an in-memory tree and on a
/// tree read back from `conav-sim plan --export-tree`.
struct NodeView {
  geometry::Pose2 pose;
  long parent = -1;
  double cost = 0.0;
  std::vector<geometry::Pose2> edge;
};

std::vector<NodeView> view_of(const planning::Tree& tree);

/// Checks the tree invariants of the planner's contract and returns what is broken (empty when
/// all hold):
///  * exactly one root, node 0, at the goal, cost 0, no edge;
///  * every node reaches the root through its parents;
///  * cost(n) = cost(parent) + Dist(pose(n) -> pose(parent)) (asymmetric metric, seed eq. (3));
///  * every edge starts at its node's pose, ends at its parent's within edge_tolerance_m, has
///    points at most step_m apart, and is collision-free with clearance_m;
///  * when `start_node` >= 0: the path starts at the start pose, ends at the goal, and its
///    points are at most step_m apart.
std::vector<std::string> tree_violations(const std::vector<NodeView>& nodes,
                                         const geometry::Scenario& scenario,
                                         const planning::PlannerParams& params, long start_node,
                                         const std::vector<geometry::Pose2>& path);

}  // namespace conav::testing
