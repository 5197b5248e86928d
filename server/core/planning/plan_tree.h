#pragma once

#include <atomic>
#include <cstddef>
#include <memory>

#include "server/core/geometry/scenario.h"
#include "server/core/planning/planned_tree.h"
#include "server/core/planning/planner_params.h"

namespace conav::planning {

enum class PlanStatus {
  kSolved,   ///< x(t0) is connected to x_f.
  kTimeout,  ///< The time budget ran out before x(t0) was connected.
};

struct PlanResult {
  PlanStatus status = PlanStatus::kTimeout;
  /// The whole tree, also when x(t0) was not connected (then it has no path).
  std::shared_ptr<const PlannedTree> tree;
  double plan_time_s = 0.0;    ///< Wall time of the growth alone.
  std::size_t iterations = 0;  ///< Samples drawn.
};

/// Grows a BackwardRrtStar tree from scenario.goal until it connects scenario.start and has
/// params.max_nodes nodes, or params.max_time_s passes.
/// @throws std::invalid_argument for invalid params, or a scenario that fails
///   validate_scenario() with params.clearance_m (the message says which check failed).
/// `cancel`, when given, stops growth as soon as it reads true (the result is then as for a
/// timeout).
PlanResult plan_tree(const geometry::Scenario& scenario, const PlannerParams& params,
                     const std::atomic<bool>* cancel = nullptr);

/// Limits OMPL's console output to warnings and errors, process-wide: its info lines (one per
/// planner set-up) are noise in tools and servers.
void silence_planner_info_logs();

}  // namespace conav::planning
