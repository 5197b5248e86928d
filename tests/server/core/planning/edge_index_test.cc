#include "server/core/planning/edge_index.h"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "server/core/planning/plan_tree.h"

namespace conav::planning {
namespace {

/// The scan of Algorithm 3's loop: the nearest point of any edge, by brute force.
double brute_force_nearest(const Tree& tree, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const TreeNode& n : tree.nodes()) {
    for (const geometry::Pose2& q : n.edge) best = std::min(best, (q.position() - p).norm());
  }
  return best;
}

TEST(EdgeIndexTest, AgreesWithBruteForceOnRandomQueries) {
  PlannerParams params;
  params.max_nodes = 1500;
  const PlanResult r = plan_tree(geometry::builtin_scenario("default"), params);
  const Tree& tree = r.tree->tree();
  const EdgeIndex& index = r.tree->edge_index();
  std::size_t points = 0;
  for (const TreeNode& n : tree.nodes()) points += n.edge.size();
  EXPECT_EQ(index.num_points(), points);

  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 11.0);  // Inside and outside the map.
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector2d p(u(rng), u(rng));
    const EdgeIndex::Hit hit = index.nearest(p);
    ASSERT_NE(hit.node, kNoNode);
    ASSERT_LT(hit.point, tree.node(hit.node).edge.size());
    // The hit is a real point of that edge, at the reported distance...
    ASSERT_NEAR((tree.node(hit.node).edge[hit.point].position() - p).norm(), hit.distance_m, 1e-12);
    // ...and nothing is closer.
    ASSERT_NEAR(hit.distance_m, brute_force_nearest(tree, p), 1e-12);
  }
}

TEST(EdgeIndexTest, ATreeWithoutEdgesHasNoHit) {
  const EdgeIndex index{Tree({1, 1, 0})};
  EXPECT_EQ(index.num_points(), 0u);
  EXPECT_EQ(index.nearest({0, 0}).node, kNoNode);
}

TEST(EdgeIndexTest, SurvivesAMove) {
  Tree t({0, 0, 0});
  t.add({1, 0, 0}, t.root(), 1.0, {{1, 0, 0}, {0.5, 0, 0}, {0, 0, 0}});
  EdgeIndex a(t);
  EdgeIndex b(std::move(a));
  const EdgeIndex::Hit hit = b.nearest({0.6, 0.1});
  EXPECT_EQ(hit.node, 1u);
  EXPECT_EQ(hit.point, 1u);
  EXPECT_NEAR(hit.distance_m, std::hypot(0.1, 0.1), 1e-12);
}

}  // namespace
}  // namespace conav::planning
