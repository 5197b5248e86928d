#pragma once

#include <nlohmann/json.hpp>

#include "server/core/geometry/scenario.h"
#include "server/core/planning/planned_tree.h"
#include "server/core/planning/planner_params.h"

namespace conav::report {

/// Every planner parameter by name, with its value (units in the names' suffixes).
nlohmann::json planner_params_json(const planning::PlannerParams& params);

/// A pose as [x_m, y_m, theta_rad].
nlohmann::json pose_json(const geometry::Pose2& pose);

/// The whole tree for display and checking:
/// {"map": {"bounds": [x_min, y_min, x_max, y_max], "obstacles": [{"x", "y", "r"}, ...]},
///  "params": {...}, "start": [x, y, theta], "goal": [x, y, theta],
///  "nodes": [{"id", "pose", "parent" (-1 for the root), "cost", "edge": [[x, y, theta], ...]}],
///  "start_node": id or -1, "path": [[x, y, theta], ...]}.
/// "edge" is the child -> parent trajectory: first the node's pose, last its parent's.
nlohmann::json tree_json(const geometry::Scenario& scenario, const planning::PlannerParams& params,
                         const planning::PlannedTree& tree);

}  // namespace conav::report
