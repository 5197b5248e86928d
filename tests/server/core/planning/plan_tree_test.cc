#include "server/core/planning/plan_tree.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include "server/core/geometry/distance_field.h"
#include "tests/support/tree_invariants.h"

namespace conav::planning {
namespace {

using ::testing::HasSubstr;

PlannerParams params_with(std::size_t nodes, std::uint32_t seed) {
  PlannerParams p;
  p.max_nodes = nodes;
  p.seed = seed;
  return p;
}

class PlanTreeTest : public ::testing::Test {
 protected:
  void SetUp() override { ompl::msg::setLogLevel(ompl::msg::LOG_WARN); }
};

TEST_F(PlanTreeTest, TreeKeepsEveryInvariantOnBothScenariosAndManySeeds) {
  for (const char* name : {"default", "trap"}) {
    const geometry::Scenario s = geometry::builtin_scenario(name);
    for (std::uint32_t seed = 1; seed <= 4; ++seed) {
      const PlannerParams p = params_with(1200, seed);
      const PlanResult r = plan_tree(s, p);
      ASSERT_EQ(r.status, PlanStatus::kSolved) << name << " seed " << seed;
      const PlannedTree& t = *r.tree;
      EXPECT_EQ(t.tree().size(), 1200u);
      EXPECT_GE(r.iterations, 1199u);
      const auto bad = testing::tree_violations(testing::view_of(t.tree()), s, p,
                                                static_cast<long>(t.start_node()), t.path());
      EXPECT_TRUE(bad.empty()) << name << " seed " << seed << ": " << ::testing::PrintToString(bad);
      EXPECT_DOUBLE_EQ(t.path_cost(), t.tree().node(t.start_node()).cost);
      // The path is no shorter than the straight line and not absurdly longer.
      const double straight = (s.goal.position() - s.start.position()).norm();
      EXPECT_GE(t.path_length_m(), straight - 1e-9);
      EXPECT_LT(t.path_length_m(), 2.0 * straight);
    }
  }
}

TEST_F(PlanTreeTest, ChildListsMatchParentLinks) {
  const PlanResult r = plan_tree(geometry::builtin_scenario("default"), params_with(1500, 9));
  const Tree& t = r.tree->tree();
  std::size_t links = 0;
  for (NodeId id = 0; id < t.size(); ++id) {
    for (NodeId child : t.node(id).children) {
      ASSERT_EQ(t.node(child).parent, id);
      ++links;
    }
  }
  EXPECT_EQ(links, t.size() - 1);
}

TEST_F(PlanTreeTest, SameSeedSameTreeOtherSeedOtherTree) {
  const geometry::Scenario s = geometry::builtin_scenario("default");
  const PlanResult a = plan_tree(s, params_with(1000, 5));
  const PlanResult b = plan_tree(s, params_with(1000, 5));
  const PlanResult c = plan_tree(s, params_with(1000, 6));
  ASSERT_EQ(a.tree->tree().size(), b.tree->tree().size());
  for (NodeId id = 0; id < a.tree->tree().size(); ++id) {
    const TreeNode& x = a.tree->tree().node(id);
    const TreeNode& y = b.tree->tree().node(id);
    ASSERT_EQ(x.pose, y.pose);
    ASSERT_EQ(x.parent, y.parent);
    ASSERT_EQ(x.cost, y.cost);
    ASSERT_EQ(x.edge, y.edge);
  }
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_NE(a.tree->tree().node(1).pose, c.tree->tree().node(1).pose);
}

TEST_F(PlanTreeTest, RewiringOnlyLowersThePathCostAsTheTreeGrows) {
  // With one seed, the 4000-node run passes through the 500-node run's exact state, and
  // RRT* rewiring never raises a cost.
  const geometry::Scenario s = geometry::builtin_scenario("default");
  const double small = plan_tree(s, params_with(500, 2)).tree->path_cost();
  const double large = plan_tree(s, params_with(4000, 2)).tree->path_cost();
  EXPECT_LE(large, small);
  EXPECT_LT(large, small - 1e-6) << "4000 nodes found nothing better than 500";
}

TEST_F(PlanTreeTest, EnclosedStartTimesOutWithATreeButNoPath) {
  geometry::Scenario s = geometry::builtin_scenario("default");
  s.map.obstacles.clear();
  // A ring of overlapping circles around the start.
  for (int k = 0; k < 16; ++k) {
    const double a = 2.0 * M_PI * k / 16.0;
    s.map.obstacles.push_back(
        {Eigen::Vector2d(2.0 + 1.2 * std::cos(a), 5.0 + 1.2 * std::sin(a)), 0.35});
  }
  s.start = {2.0, 5.0, 0.0};
  PlannerParams p = params_with(500, 1);
  p.max_time_s = 0.3;
  const PlanResult r = plan_tree(s, p);
  EXPECT_EQ(r.status, PlanStatus::kTimeout);
  EXPECT_FALSE(r.tree->has_path());
  EXPECT_GT(r.tree->tree().size(), 1u);
  EXPECT_TRUE(testing::tree_violations(testing::view_of(r.tree->tree()), s, p, -1, {}).empty());
}

TEST_F(PlanTreeTest, RejectsInvalidScenariosAndParams) {
  geometry::Scenario s = geometry::builtin_scenario("default");
  s.start = {3.0, 5.2, 0.0};
  try {
    plan_tree(s, PlannerParams{});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("start pose"));
  }
  PlannerParams p;
  p.max_extend_m = -1;
  EXPECT_THROW(plan_tree(geometry::builtin_scenario("default"), p), std::invalid_argument);
}

TEST_F(PlanTreeTest, StartAtTheGoalIsSolvedAtTheRoot) {
  geometry::Scenario s = geometry::builtin_scenario("default");
  s.start = s.goal;
  const PlanResult r = plan_tree(s, params_with(50, 1));
  EXPECT_EQ(r.status, PlanStatus::kSolved);
  EXPECT_EQ(r.tree->start_node(), r.tree->tree().root());
  EXPECT_EQ(r.tree->path().size(), 1u);
}

}  // namespace
}  // namespace conav::planning

namespace conav::planning {
namespace {

// The checker above must be able to fail: break a good tree in each way it checks.
TEST_F(PlanTreeTest, InvariantCheckerCatchesBrokenTrees) {
  const geometry::Scenario s = geometry::builtin_scenario("default");
  const PlannerParams p = params_with(300, 1);
  const PlanResult r = plan_tree(s, p);
  const auto good = testing::view_of(r.tree->tree());
  const long start = static_cast<long>(r.tree->start_node());
  const auto& path = r.tree->path();
  ASSERT_TRUE(testing::tree_violations(good, s, p, start, path).empty());

  auto broken = [&](auto mutate) {
    auto nodes = good;
    auto pth = path;
    mutate(nodes, pth);
    return !testing::tree_violations(nodes, s, p, start, pth).empty();
  };
  using Nodes = std::vector<testing::NodeView>;
  using Path = std::vector<geometry::Pose2>;
  EXPECT_TRUE(broken([](Nodes& n, Path&) { n[5].cost += 0.5; }));
  EXPECT_TRUE(broken([](Nodes& n, Path&) { n[7].edge.back().x += 0.3; }));
  EXPECT_TRUE(broken([](Nodes& n, Path&) { n[7].edge.front().y += 0.01; }));
  EXPECT_TRUE(broken([&](Nodes& n, Path&) {
    n[9].edge.insert(n[9].edge.begin() + 1, geometry::Pose2{3.0, 5.2, 0.0});  // In obstacle 0.
  }));
  EXPECT_TRUE(broken([](Nodes& n, Path&) { n[3].parent = 3; }));
  EXPECT_TRUE(broken([](Nodes& n, Path&) { n[0].pose.x += 1.0; }));
  EXPECT_TRUE(broken([](Nodes&, Path& pth) { pth.erase(pth.begin() + 3, pth.begin() + 6); }));
  EXPECT_TRUE(broken([](Nodes&, Path& pth) { pth.pop_back(); }));
}

}  // namespace
}  // namespace conav::planning

namespace conav::planning {
namespace {

/// The distance from p to an axis-aligned rectangle (0 inside).
double to_rect(const Eigen::Vector2d& p, double x0, double y0, double x1, double y1) {
  return std::hypot(std::max({x0 - p.x(), 0.0, p.x() - x1}),
                    std::max({y0 - p.y(), 0.0, p.y() - y1}));
}

// A 10 m room drawn as a grid (0.05 m) with a wall across it at x = 4.9-5.1 m and a 0.9 m door
// at y = 6.0-6.9 m. Breaking it looks like: an edge through the wall (the grid not checked), or
// no path (the door judged shut by a clearance bound far too low).
TEST_F(PlanTreeTest, OnAGridMapEveryEdgeKeepsItsClearanceToTheWallAndThePathTakesTheDoor) {
  geometry::OccupancyGrid g;
  g.width = g.height = 200;
  g.resolution_m = 0.05;
  g.cells.assign(std::size_t{200} * 200, 0);
  for (std::uint32_t y = 0; y < 200; ++y) {
    if (y >= 120 && y < 138) continue;  // The door: cells 6.0-6.9 m.
    for (std::uint32_t x = 98; x < 102; ++x)
      g.cells[g.index(x, y)] = geometry::OccupancyGrid::kOccupied;
  }
  geometry::Scenario s;
  s.name = "grid-wall";
  s.map.bounds = {0.0, 0.0, 10.0, 10.0};
  s.map.grid = std::make_shared<geometry::DistanceField>(g);
  s.start = {1.0, 3.0, 0.0};
  s.goal = {9.0, 3.0, 0.0};
  PlannerParams p = params_with(3000, 3);
  p.max_time_s = 60.0;
  const PlanResult r = plan_tree(s, p);
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  const Tree& t = r.tree->tree();
  const auto wall_gap = [](const Eigen::Vector2d& q) {
    return std::min(to_rect(q, 4.9, 0.0, 5.1, 6.0), to_rect(q, 4.9, 6.9, 5.1, 10.0));
  };
  for (NodeId id = 0; id < t.size(); ++id) {
    for (const geometry::Pose2& q : t.node(id).edge) {
      ASSERT_GE(wall_gap(q.position()), p.clearance_m) << "node " << id;
    }
  }
  bool through_door = false;
  for (const geometry::Pose2& q : r.tree->path()) {
    through_door |= std::abs(q.x - 5.0) < 0.1 && q.y > 6.0 && q.y < 6.9;
  }
  EXPECT_TRUE(through_door);
  // A start inside the wall is refused, naming the grid.
  s.start = {5.0, 3.0, 0.0};
  EXPECT_THAT([&] { plan_tree(s, p); }, ::testing::ThrowsMessage<std::invalid_argument>(
                                            HasSubstr("grid's nearest blocking")));
}

}  // namespace
}  // namespace conav::planning
