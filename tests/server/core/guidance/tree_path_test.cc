#include "server/core/guidance/tree_path.h"

#include <gtest/gtest.h>

#include "server/core/planning/plan_tree.h"
#include "tests/support/allocation_counter.h"

namespace conav::guidance {
namespace {

using planning::NodeId;

std::shared_ptr<const planning::PlannedTree> planned() {
  planning::silence_planner_info_logs();
  planning::PlannerParams p;
  p.max_nodes = 1000;
  static const auto tree = planning::plan_tree(geometry::builtin_scenario("default"), p).tree;
  return tree;
}

TEST(TreePathTest, IsTheBranchPolylineOfEveryNode) {
  const auto tree = planned();
  TreePath path(tree->tree());
  for (NodeId n = 0; n < tree->tree().size(); n += 7) {
    path.assign(n);
    const std::vector<geometry::Pose2> expected = tree->path_from(n);
    ASSERT_EQ(path.size(), expected.size()) << "node " << n;
    ASSERT_EQ(path.poses(), expected);
    for (std::size_t i = 0; i < expected.size(); i += 3) {
      ASSERT_EQ(path.point(i), expected[i].position());
    }
    ASSERT_EQ(path.first_node(), n);
  }
}

TEST(TreePathTest, NearestIsTheClosestPoint) {
  const auto tree = planned();
  TreePath path(tree->tree());
  path.assign(tree->start_node());
  const auto poses = path.poses();
  for (const Eigen::Vector2d& x :
       {Eigen::Vector2d(2, 2), Eigen::Vector2d(5, 5), Eigen::Vector2d(9, 1)}) {
    const TreePath::Nearest near = path.nearest(x);
    double best = 1e9;
    for (const auto& p : poses) best = std::min(best, (p.position() - x).norm());
    EXPECT_DOUBLE_EQ(near.distance_m, best);
    EXPECT_DOUBLE_EQ((path.point(near.index) - x).norm(), best);
  }
}

TEST(TreePathTest, AssignNeverGrowsItsBuffers) {
  const auto tree = planned();
  TreePath path(tree->tree());
  path.assign(tree->start_node());
  EXPECT_GT(path.size(), 1u);
  testing::start_counting_allocations();
  for (NodeId n = 0; n < tree->tree().size(); ++n) path.assign(n);
  EXPECT_EQ(testing::stop_counting_allocations(), 0);
  EXPECT_THROW(path.assign(static_cast<NodeId>(tree->tree().size())), std::invalid_argument);
}

TEST(TreePathTest, TheRootAloneIsTheGoalPoint) {
  const auto tree = planned();
  TreePath path(tree->tree());
  path.assign(tree->tree().root());
  ASSERT_EQ(path.size(), 1u);
  EXPECT_EQ(path.point(0), tree->tree().node(0).pose.position());
  EXPECT_EQ(path.nearest({0, 0}).index, 0u);
}

}  // namespace
}  // namespace conav::guidance
