#include "server/core/planning/plan_tree.h"

#include <chrono>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include "server/core/common/check.h"
#include "server/core/planning/backward_rrt_star.h"

namespace conav::planning {

namespace ob = ompl::base;

PlanResult plan_tree(const geometry::Scenario& scenario, const PlannerParams& params) {
  validate(params);
  geometry::validate_scenario(scenario, params.clearance_m);
  auto checker = std::make_shared<const CollisionChecker>(scenario.map, params.clearance_m);

  auto space = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds bounds(2);
  const geometry::Bounds& b = scenario.map.bounds;
  bounds.setLow(0, b.x_min);
  bounds.setHigh(0, b.x_max);
  bounds.setLow(1, b.y_min);
  bounds.setHigh(1, b.y_max);
  space->setBounds(bounds);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([checker](const ob::State* s) {
    const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
    return checker->is_free(Eigen::Vector2d(se2->getX(), se2->getY()));
  });
  si->setup();

  auto to_state = [&](const geometry::Pose2& p) {
    ob::ScopedState<ob::SE2StateSpace> s(space);
    s->setXY(p.x, p.y);
    s->setYaw(p.theta);
    return s;
  };
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->addStartState(to_state(scenario.start));
  auto goal = std::make_shared<ob::GoalState>(si);
  goal->setState(to_state(scenario.goal));
  pdef->setGoal(goal);

  BackwardRrtStar planner(si, checker, params);
  planner.setProblemDefinition(pdef);
  planner.setup();
  const auto t0 = std::chrono::steady_clock::now();
  const ob::PlannerStatus status =
      planner.solve(ob::timedPlannerTerminationCondition(params.max_time_s));
  const auto t1 = std::chrono::steady_clock::now();

  PlanResult result;
  result.plan_time_s = std::chrono::duration<double>(t1 - t0).count();
  result.iterations = planner.iterations();
  result.status =
      status == ob::PlannerStatus::EXACT_SOLUTION ? PlanStatus::kSolved : PlanStatus::kTimeout;
  const NodeId start = planner.start_node();
  std::unique_ptr<Tree> tree = planner.release_tree();
  CONAV_INVARIANT(tree != nullptr, "solve() ran on a valid problem, so it built a tree");
  result.tree = std::make_shared<const PlannedTree>(std::move(*tree), start);
  return result;
}

}  // namespace conav::planning
