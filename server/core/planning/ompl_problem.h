#pragma once

#include <memory>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>

#include "server/core/geometry/pose2.h"
#include "server/core/planning/collision_checker.h"

namespace conav::planning {

/// OMPL's SE(2) space over the checker's bounds, with the checker as state validity checker
/// (a state is valid when its position is free). Set up and ready for planners: ours and
/// OMPL's own (the benchmarks run stock RRTstar on exactly this).
ompl::base::SpaceInformationPtr make_se2_space_information(
    std::shared_ptr<const CollisionChecker> checker);

/// A problem start -> goal on `si`, the goal as an ompl::base::GoalState.
ompl::base::ProblemDefinitionPtr make_problem(const ompl::base::SpaceInformationPtr& si,
                                              const geometry::Pose2& start,
                                              const geometry::Pose2& goal);

/// Reads an SE(2) state as a pose.
geometry::Pose2 to_pose(const ompl::base::State* state);

}  // namespace conav::planning
