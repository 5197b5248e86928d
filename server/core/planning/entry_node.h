#pragma once

#include "server/core/geometry/map.h"
#include "server/core/geometry/pose2.h"
#include "server/core/planning/planned_tree.h"
#include "server/core/planning/planner_params.h"

namespace conav::planning {

/// Where a robot at `start` enters a finished tree grown for another start: the node n
/// minimising cost(n) + Dist(start -> n) among nodes within max_extend_m whose steering
/// trajectory from `start` arrives collision-free on `map` (RRT*'s choose-parent, without
/// changing the shared tree). kNoNode when none is reachable. Linear in the tree.
NodeId find_entry_node(const PlannedTree& tree, const geometry::Map& map,
                       const geometry::Pose2& start, const PlannerParams& params);

}  // namespace conav::planning
