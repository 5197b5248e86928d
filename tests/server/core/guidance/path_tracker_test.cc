#include "server/core/guidance/path_tracker.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "server/core/planning/plan_tree.h"

namespace conav::guidance {
namespace {

using planning::kNoNode;
using planning::NodeId;

std::shared_ptr<const planning::PlannedTree> planned(std::size_t nodes) {
  planning::silence_planner_info_logs();
  planning::PlannerParams p;
  p.max_nodes = nodes;
  return planning::plan_tree(geometry::builtin_scenario("default"), p).tree;
}

double edge_distance(const planning::Tree& t, NodeId n, const Eigen::Vector2d& x) {
  double d = 1e18;
  for (const auto& p : t.node(n).edge) d = std::min(d, (p.position() - x).norm());
  return d;
}

TEST(PathTrackerTest, IndexedNewPathMatchesTheScanOfAlgorithmThree) {
  const auto tree = planned(2000);
  const planning::Tree& t = tree->tree();
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-0.5, 10.5), d(0.0, 1.5);
  int kept = 0, switched = 0;
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector2d x(u(rng), u(rng));
    const double d_curr = d(rng);
    const NodeId fast = find_new_branch(*tree, x, d_curr);
    const NodeId scan = find_new_branch_by_scan(t, x, d_curr);
    ASSERT_EQ(fast == kNoNode, scan == kNoNode) << "query " << i;
    if (fast == kNoNode) {
      ++kept;
      continue;
    }
    ++switched;
    // Ties may name different nodes: the edges must be equally near and nearer than d_curr.
    ASSERT_DOUBLE_EQ(edge_distance(t, fast, x), edge_distance(t, scan, x));
    ASSERT_LT(edge_distance(t, fast, x), d_curr);
  }
  // Both answers were exercised.
  EXPECT_GT(kept, 500);
  EXPECT_GT(switched, 500);
}

TEST(PathTrackerTest, TempGoalIsLookaheadPointsAhead) {
  const auto tree = planned(1000);
  PathTracker tracker(tree, 20, 0.6);
  const auto& path = tracker.path();
  const Eigen::Vector2d x = path.point(30) + Eigen::Vector2d(0.0, 0.01);
  const TempGoal g = tracker.update(x);
  EXPECT_FALSE(g.new_path);
  EXPECT_EQ(g.path_id, tree->start_node());
  EXPECT_EQ(g.nearest_index, 30u);
  EXPECT_EQ(g.point_m, path.point(50));
  EXPECT_NEAR(g.distance_to_path_m, 0.01, 1e-3);
}

TEST(PathTrackerTest, PastTheEndOfThePathTheTempGoalIsTheGoal) {
  const auto tree = planned(1000);
  PathTracker tracker(tree, 20, 0.6);
  const std::size_t last = tracker.path().size() - 1;
  const TempGoal g = tracker.update(tracker.path().point(last - 5));
  EXPECT_EQ(g.point_m, tree->tree().node(0).pose.position());  // x_f.
}

TEST(PathTrackerTest, StrayingBeyondDmaxOffersTheNearestBranch) {
  const auto tree = planned(2000);
  PathTracker tracker(tree, 20, 0.6);
  // The path runs between the rows of obstacles; a point near the top wall is far from it.
  const Eigen::Vector2d far(5.0, 9.3);
  ASSERT_GT(tracker.path().nearest(far).distance_m, 0.6);
  const TempGoal g = tracker.update(far);
  EXPECT_TRUE(g.new_path);
  EXPECT_NE(g.path_id, tree->start_node());
  EXPECT_EQ(g.path_id, find_new_branch(*tree, far, g.distance_to_path_m));
  EXPECT_LT(tracker.path().nearest(far).distance_m, 0.2);  // The tree is dense there.
  // Staying there is no further switch.
  EXPECT_FALSE(tracker.update(far).new_path);
  tracker.reset();
  EXPECT_EQ(tracker.path().first_node(), tree->start_node());
}

TEST(PathTrackerTest, NoCloserBranchKeepsThePath) {
  // A two-branch tree: the path from node 2, and a far-away branch from node 3.
  planning::Tree t({0, 0, 0});
  const NodeId a = t.add({1, 0, 0}, t.root(), 1.0, {{1, 0, 0}, {0.5, 0, 0}, {0, 0, 0}});
  const NodeId b = t.add({2, 0, 0}, a, 1.0, {{2, 0, 0}, {1.5, 0, 0}, {1, 0, 0}});
  t.add({0, 5, 0}, t.root(), 5.0, {{0, 5, 0}, {0, 2.5, 0}, {0, 0, 0}});
  auto tree = std::make_shared<const planning::PlannedTree>(std::move(t), b);
  PathTracker tracker(tree, 1, 0.5);
  // 1 m below the path, and farther from the other branch: rejected, but no closer branch.
  const TempGoal g = tracker.update({1.5, -1.0});
  EXPECT_GT(g.distance_to_path_m, 0.5);
  EXPECT_FALSE(g.new_path);
  EXPECT_EQ(g.path_id, b);
  // Near the other branch: switched to it.
  const TempGoal h = tracker.update({0.3, 3.0});
  EXPECT_TRUE(h.new_path);
  EXPECT_EQ(h.path_id, 3u);
}

/// Straight edge trajectory from a to b, 5 cm apart.
std::vector<geometry::Pose2> straight(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const int n = static_cast<int>(std::ceil((b - a).norm() / 0.05));
  std::vector<geometry::Pose2> out;
  for (int i = 0; i <= n; ++i) {
    const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(i) / n);
    out.push_back({p.x(), p.y(), 0.0});
  }
  return out;
}

// A path that loops back past its own start: (0,0) -> (1,0) -> (1,-1) -> (0,-0.15) ->
// (-0.3,3), its last leg passing 1.4 cm from the start. Once the robot has come round the
// loop, the temp goal must not be sent back round it.
TEST(PathTrackerTest, AnAlreadyTravelledLoopDoesNotPullTheTempGoalBack) {
  const std::vector<Eigen::Vector2d> corners{{-0.3, 3}, {0, -0.15}, {1, -1}, {1, 0}, {0, 0}};
  planning::Tree t({corners[0].x(), corners[0].y(), 0});
  NodeId parent = t.root();
  for (std::size_t i = 1; i < corners.size(); ++i) {
    parent = t.add({corners[i].x(), corners[i].y(), 0}, parent, 1.0,
                   straight(corners[i], corners[i - 1]));
  }
  auto tree = std::make_shared<const planning::PlannedTree>(std::move(t), parent);
  PathTracker tracker(tree, 4, 0.6);
  const TreePath& path = tracker.path();
  // Drive round the loop: every point until the corner (0, -0.15).
  std::size_t i = 0;
  for (; (path.point(i) - Eigen::Vector2d(0, -0.15)).norm() > 1e-9; ++i) {
    tracker.update(path.point(i));
  }
  const Eigen::Vector2d near_start(0.05, 0.02);
  const TempGoal g = tracker.update(near_start);
  EXPECT_FALSE(g.new_path);
  EXPECT_GT(g.nearest_index, i);  // On the last leg...
  EXPECT_GT(g.point_m.y(), 0.1);  // ...and the temp goal up it, not back round the loop.
  EXPECT_LT(std::abs(g.point_m.x()), 0.1);
  // A fresh tracker at the same place takes the loop's beginning, as the seed's argmin does.
  PathTracker fresh(tree, 4, 0.6);
  EXPECT_LT(fresh.update(near_start).nearest_index, 5u);
}

// The path runs (1, 3) -> (5, 3) -> goal (9, 3); another branch (2, 3.6) -> (5, 4.5) -> goal
// goes above. An obstacle the planner did not know sits on the path at (4, 3).
struct TwoWays {
  std::shared_ptr<const planning::PlannedTree> tree;
  NodeId straight_start = kNoNode, detour_start = kNoNode;
};
TwoWays two_ways() {
  planning::Tree t({9, 3, 0});
  const NodeId mid = t.add({5, 3, 0}, t.root(), 4.0, straight({5, 3}, {9, 3}));
  const NodeId start = t.add({1, 3, 0}, mid, 4.0, straight({1, 3}, {5, 3}));
  const NodeId up = t.add({5, 4.5, 0}, t.root(), 4.3, straight({5, 4.5}, {9, 3}));
  const NodeId detour = t.add({2, 3.6, 0}, up, 3.1, straight({2, 3.6}, {5, 4.5}));
  TwoWays w;
  w.tree = std::make_shared<const planning::PlannedTree>(std::move(t), start);
  w.straight_start = start;
  w.detour_start = detour;
  return w;
}

TEST(PathTrackerTest, AnUnknownObstacleOnThePathAheadGetsABranchRoundIt) {
  const TwoWays w = two_ways();
  PathTracker tracker(w.tree, 4, 0.5);
  const RerouteParams p;  // Ring sqrt(0.3^2 + 0.5) = 0.77 m.
  const std::vector<MovingCircle> box{{Eigen::Vector2d(4, 3), 0.3, Eigen::Vector2d::Zero()}};
  const Eigen::Vector2d x(1.5, 3.0);
  tracker.update(x);
  EXPECT_TRUE(path_ahead_blocked(tracker.path(), 0, box, p));
  EXPECT_TRUE(tracker.reroute(x, box, p));
  EXPECT_EQ(tracker.path().first_node(), w.detour_start);
  EXPECT_FALSE(tracker.reroute(x, box, p)) << "the detour is clear: it stays";
  // The detour is 1.2 m away, beyond d_max: Algorithm 3 would take the nearest branch, the
  // blocked one, and the pilot would be sent straight back to the box.
  const TempGoal g = tracker.update({1.2, 3.0});
  EXPECT_FALSE(g.new_path);
  EXPECT_EQ(g.path_id, w.detour_start);
  // Once the box is gone the veto is lifted.
  EXPECT_FALSE(tracker.reroute({1.2, 3.0}, {}, p));
  EXPECT_TRUE(tracker.update({1.2, 3.0}).new_path);
  EXPECT_EQ(tracker.path().first_node(), w.straight_start);
}

TEST(PathTrackerTest, MovingFarOrNoWayRoundObstaclesLeaveThePath) {
  const TwoWays w = two_ways();
  const RerouteParams p;
  const Eigen::Vector2d x(1.5, 3.0);
  {  // Crossing at 0.5 m/s: the CBF's business, not the planner's.
    PathTracker tracker(w.tree, 4, 0.5);
    const std::vector<MovingCircle> walker{{Eigen::Vector2d(4, 3), 0.3, Eigen::Vector2d(0, 0.5)}};
    EXPECT_FALSE(tracker.reroute(x, walker, p));
    EXPECT_EQ(tracker.path().first_node(), w.straight_start);
  }
  {  // Beyond the 3 m horizon ahead.
    PathTracker tracker(w.tree, 4, 0.5);
    const std::vector<MovingCircle> far{{Eigen::Vector2d(7.5, 3), 0.3, Eigen::Vector2d::Zero()}};
    EXPECT_FALSE(tracker.reroute(x, far, p));
  }
  {  // A wall across both ways: nothing better to offer, the path stays.
    PathTracker tracker(w.tree, 4, 0.5);
    std::vector<MovingCircle> wall;
    for (double y = 2.0; y <= 5.0; y += 0.5) wall.push_back({{4, y}, 0.3, {0, 0}});
    EXPECT_FALSE(tracker.reroute(x, wall, p));
    EXPECT_EQ(tracker.path().first_node(), w.straight_start);
  }
}

TEST(PathTrackerTest, RejectsMissingTreesAndBadDmax) {
  EXPECT_THROW(PathTracker(nullptr, 10, 0.5), std::invalid_argument);
  planning::Tree t({0, 0, 0});
  auto no_path = std::make_shared<const planning::PlannedTree>(std::move(t), kNoNode);
  EXPECT_THROW(PathTracker(no_path, 10, 0.5), std::invalid_argument);
  EXPECT_THROW(PathTracker(planned(50), 10, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace conav::guidance
