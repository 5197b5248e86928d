#pragma once

#include <string>

#include "server/core/geometry/scenario.h"
#include "server/core/planning/planned_tree.h"

namespace conav::report {

/// Draws a plan like the seed's Fig. 5a: the bounds, the obstacles (grey) with their
/// clearance rings (red), the tree's edges (thin blue), the suggested path (dashed black),
/// the start x(t0) (blue dot) and the goal x_f (red x).
std::string plan_svg(const geometry::Scenario& scenario, const planning::PlannedTree& tree,
                     double clearance_m);

}  // namespace conav::report
