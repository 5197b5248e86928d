#include "server/core/planning/ompl_problem.h"

#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/spaces/SE2StateSpace.h>

namespace conav::planning {

namespace ob = ompl::base;

ob::SpaceInformationPtr make_se2_space_information(
    std::shared_ptr<const CollisionChecker> checker) {
  auto space = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds bounds(2);
  const geometry::Bounds& b = checker->map().bounds;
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
  return si;
}

ob::ProblemDefinitionPtr make_problem(const ob::SpaceInformationPtr& si,
                                      const geometry::Pose2& start, const geometry::Pose2& goal) {
  const auto to_state = [&](const geometry::Pose2& p) {
    ob::ScopedState<ob::SE2StateSpace> s(si->getStateSpace());
    s->setXY(p.x, p.y);
    s->setYaw(p.theta);
    return s;
  };
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->addStartState(to_state(start));
  auto g = std::make_shared<ob::GoalState>(si);
  g->setState(to_state(goal));
  pdef->setGoal(g);
  return pdef;
}

geometry::Pose2 to_pose(const ob::State* state) {
  const auto* s = state->as<ob::SE2StateSpace::StateType>();
  return geometry::Pose2{s->getX(), s->getY(), s->getYaw()};
}

}  // namespace conav::planning
