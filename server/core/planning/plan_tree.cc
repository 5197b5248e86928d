#include "server/core/planning/plan_tree.h"

#include <chrono>

#include <ompl/util/Console.h>

#include "server/core/common/check.h"
#include "server/core/planning/backward_rrt_star.h"
#include "server/core/planning/ompl_problem.h"

namespace conav::planning {

namespace ob = ompl::base;

PlanResult plan_tree(const geometry::Scenario& scenario, const PlannerParams& params,
                     const std::atomic<bool>* cancel) {
  validate(params);
  geometry::validate_scenario(scenario, params.clearance_m);
  auto checker = std::make_shared<const CollisionChecker>(scenario.map, params.clearance_m);
  const ob::SpaceInformationPtr si = make_se2_space_information(checker);

  BackwardRrtStar planner(si, checker, params);
  planner.setProblemDefinition(make_problem(si, scenario.start, scenario.goal));
  planner.setup();
  const auto t0 = std::chrono::steady_clock::now();
  ob::PlannerTerminationCondition ptc = ob::timedPlannerTerminationCondition(params.max_time_s);
  if (cancel != nullptr) {
    ptc = ob::plannerOrTerminationCondition(
        ptc, ob::PlannerTerminationCondition([cancel] { return cancel->load(); }));
  }
  const ob::PlannerStatus status = planner.solve(ptc);
  const auto t1 = std::chrono::steady_clock::now();

  PlanResult result;
  result.plan_time_s = std::chrono::duration<double>(t1 - t0).count();
  result.iterations = planner.iterations();
  result.status =
      status == ob::PlannerStatus::EXACT_SOLUTION ? PlanStatus::kSolved : PlanStatus::kTimeout;
  const NodeId start = planner.start_node();
  std::unique_ptr<Tree> tree = planner.release_tree();
  CONAV_INVARIANT(tree != nullptr, "solve() ran on a validated problem, so it built a tree");
  result.tree = std::make_shared<const PlannedTree>(std::move(*tree), start);
  return result;
}

void silence_planner_info_logs() { ompl::msg::setLogLevel(ompl::msg::LOG_WARN); }

}  // namespace conav::planning
