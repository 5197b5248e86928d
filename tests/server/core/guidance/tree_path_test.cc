#include "server/core/guidance/tree_path.h"

#include <cmath>
#include <limits>
#include <random>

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

// The scan passes over edges that cannot hold a nearer point: it must still find exactly the
// first nearest point a scan of every point finds, wherever the robot is and from wherever.
TEST(TreePathTest, NearestIsTheFirstClosestPointFromAnyProgressAnywhere) {
  const auto tree = planned();
  TreePath path(tree->tree());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 11.0);
  std::size_t checked = 0;
  for (NodeId n = 1; n < tree->tree().size(); n += 37) {
    path.assign(n);
    const auto poses = path.poses();
    for (int t = 0; t < 20; ++t) {
      const Eigen::Vector2d x(u(rng), u(rng));
      const std::size_t from = std::uniform_int_distribution<std::size_t>(0, poses.size())(rng);
      std::size_t best_index = std::min(from, poses.size() - 1);
      double best_sq = std::numeric_limits<double>::infinity();
      for (std::size_t i = best_index; i < poses.size(); ++i) {
        const double d = (poses[i].position() - x).squaredNorm();
        if (d < best_sq) {
          best_sq = d;
          best_index = i;
        }
      }
      const TreePath::Nearest near = path.nearest(x, from);
      ASSERT_EQ(near.index, best_index) << "node " << n << " from " << from;
      ASSERT_EQ(near.distance_m, std::sqrt(best_sq));
      ++checked;
    }
  }
  EXPECT_GT(checked, 300u);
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
