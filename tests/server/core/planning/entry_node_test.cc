#include "server/core/planning/entry_node.h"

#include <cmath>

#include <gtest/gtest.h>

#include "server/core/planning/collision_checker.h"
#include "server/core/planning/plan_tree.h"

namespace conav::planning {
namespace {

TEST(EntryNodeTest, AnotherStartEntersTheSharedTreeAtTheCheapestReachableNode) {
  silence_planner_info_logs();
  const geometry::Scenario s = geometry::builtin_scenario("default");
  PlannerParams p;
  p.max_nodes = 2000;
  const PlanResult r = plan_tree(s, p);
  const geometry::Pose2 other{1.0, 2.0, 0.5};  // Not the start the tree was grown for.
  const NodeId entry = find_entry_node(*r.tree, s.map, other, p);
  ASSERT_NE(entry, kNoNode);
  const TreeNode& n = r.tree->tree().node(entry);
  EXPECT_LE(std::hypot(n.pose.x - other.x, n.pose.y - other.y), p.max_extend_m);
  // No node in reach is cheaper once its reachability is checked: brute-force the same rule.
  const SteeringLaw law(p.steering);
  const CollisionChecker checker(s.map, p.clearance_m);
  std::vector<geometry::Pose2> traj;
  const double best = n.cost + park_kuipers_distance(other, n.pose, p.steering.metric);
  for (NodeId id = 0; id < r.tree->tree().size(); ++id) {
    const TreeNode& m = r.tree->tree().node(id);
    if (std::hypot(m.pose.x - other.x, m.pose.y - other.y) > p.max_extend_m) continue;
    const double total = m.cost + park_kuipers_distance(other, m.pose, p.steering.metric);
    if (total < best && law.steer(other, m.pose, traj).reached) {
      EXPECT_FALSE(checker.is_free(traj)) << "node " << id << " was cheaper and reachable";
    }
  }
  // The tree's own start enters at its own node.
  EXPECT_EQ(find_entry_node(*r.tree, s.map, s.start, p), r.tree->start_node());
}

TEST(EntryNodeTest, NothingInReachIsNoEntry) {
  const geometry::Scenario s = geometry::builtin_scenario("default");
  Tree t(s.goal);
  const PlannedTree tree(std::move(t), 0);
  EXPECT_EQ(find_entry_node(tree, s.map, s.start, PlannerParams{}), kNoNode);
}

}  // namespace
}  // namespace conav::planning
