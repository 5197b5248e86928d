#pragma once

#include <vector>

#include "conav/v1/conav.pb.h"
#include "server/core/planning/planned_tree.h"

namespace conav::convert {

/// The whole tree for display: every node (the root without a parent), the current path
/// (start to goal), and the node the planner's path starts at (absent without one).
void fill(const planning::PlannedTree& tree, const std::vector<geometry::Pose2>& path,
          v1::TreeResponse* out);

}  // namespace conav::convert
