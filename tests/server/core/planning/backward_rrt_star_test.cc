#include "server/core/planning/backward_rrt_star.h"

#include <gtest/gtest.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalRegion.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>

#include "server/core/geometry/scenario.h"
#include "server/core/planning/egopolar.h"
#include "server/core/planning/ompl_problem.h"

namespace conav::planning {
namespace {

namespace ob = ompl::base;

class BackwardRrtStarTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    scenario_ = geometry::builtin_scenario("default");
    params_.max_nodes = 800;
    checker_ = std::make_shared<const CollisionChecker>(scenario_.map, params_.clearance_m);
    si_ = make_se2_space_information(checker_);
  }

  geometry::Scenario scenario_;
  PlannerParams params_;
  std::shared_ptr<const CollisionChecker> checker_;
  ob::SpaceInformationPtr si_;
};

TEST_F(BackwardRrtStarTest, SolvesStartToGoalThroughTheOmplApi) {
  BackwardRrtStar planner(si_, checker_, params_);
  auto pdef = make_problem(si_, scenario_.start, scenario_.goal);
  planner.setProblemDefinition(pdef);
  planner.setup();
  const ob::PlannerStatus status = planner.solve(ob::timedPlannerTerminationCondition(30.0));
  ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION);
  ASSERT_TRUE(pdef->hasExactSolution());
  auto path = pdef->getSolutionPath()->as<ompl::geometric::PathGeometric>();
  ASSERT_GE(path->getStateCount(), 2u);
  // OMPL's direction: the problem's start first, its goal last; the tree is rooted at the goal.
  EXPECT_EQ(to_pose(path->getState(0)), scenario_.start);
  EXPECT_EQ(to_pose(path->getState(path->getStateCount() - 1)), scenario_.goal);
  EXPECT_EQ(planner.tree()->node(planner.tree()->root()).pose, scenario_.goal);
  EXPECT_EQ(planner.tree()->size(), 800u);
}

TEST_F(BackwardRrtStarTest, PlannerDataHoldsTheTreeWithChildToParentEdges) {
  BackwardRrtStar planner(si_, checker_, params_);
  planner.setProblemDefinition(make_problem(si_, scenario_.start, scenario_.goal));
  planner.setup();
  ASSERT_TRUE(planner.solve(ob::timedPlannerTerminationCondition(30.0)));
  ob::PlannerData data(si_);
  planner.getPlannerData(data);
  const Tree& tree = *planner.tree();
  ASSERT_EQ(data.numVertices(), tree.size());
  EXPECT_EQ(data.numEdges(), tree.size() - 1);
  EXPECT_EQ(data.numGoalVertices(), 1u);
  EXPECT_EQ(data.numStartVertices(), 1u);
  EXPECT_EQ(to_pose(data.getGoalVertex(0).getState()), scenario_.goal);
  EXPECT_EQ(to_pose(data.getStartVertex(0).getState()), scenario_.start);
  for (unsigned v = 0; v < data.numVertices(); ++v) {
    std::vector<unsigned> out;
    data.getEdges(v, out);
    const bool is_root = to_pose(data.getVertex(v).getState()) == scenario_.goal;
    ASSERT_EQ(out.size(), is_root ? 0u : 1u) << "vertex " << v;
    if (is_root) continue;
    // The edge's weight is the metric from child to parent.
    ob::Cost w;
    ASSERT_TRUE(data.getEdgeWeight(v, out[0], &w));
    const double d =
        park_kuipers_distance(to_pose(data.getVertex(v).getState()),
                              to_pose(data.getVertex(out[0]).getState()), params_.steering.metric);
    ASSERT_NEAR(w.value(), d, 1e-9 * (1.0 + d));
  }
  // The data owns its states: it outlives the planner's tree.
  planner.clear();
  EXPECT_EQ(to_pose(data.getGoalVertex(0).getState()), scenario_.goal);
}

TEST_F(BackwardRrtStarTest, RefusesAGoalThatIsNotAState) {
  class AnyGoal : public ob::GoalRegion {
   public:
    using ob::GoalRegion::GoalRegion;
    double distanceGoal(const ob::State*) const override { return 0.0; }
  };
  BackwardRrtStar planner(si_, checker_, params_);
  auto pdef = make_problem(si_, scenario_.start, scenario_.goal);
  pdef->setGoal(std::make_shared<AnyGoal>(si_));
  planner.setProblemDefinition(pdef);
  EXPECT_EQ(planner.solve(ob::timedPlannerTerminationCondition(1.0)),
            ob::PlannerStatus::INVALID_GOAL);
  EXPECT_EQ(planner.tree(), nullptr);
}

TEST_F(BackwardRrtStarTest, RefusesAStartInCollision) {
  BackwardRrtStar planner(si_, checker_, params_);
  planner.setProblemDefinition(make_problem(si_, {3.0, 5.2, 0.0}, scenario_.goal));
  EXPECT_EQ(planner.solve(ob::timedPlannerTerminationCondition(1.0)),
            ob::PlannerStatus::INVALID_START);
}

TEST_F(BackwardRrtStarTest, RejectsBadParamsAndAMissingChecker) {
  PlannerParams bad = params_;
  bad.start_bias = 2.0;
  EXPECT_THROW(BackwardRrtStar(si_, checker_, bad), std::invalid_argument);
  EXPECT_THROW(BackwardRrtStar(si_, nullptr, params_), std::invalid_argument);
}

}  // namespace
}  // namespace conav::planning
