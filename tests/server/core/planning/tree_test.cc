#include "server/core/planning/tree.h"

#include <gtest/gtest.h>

namespace conav::planning {
namespace {

using geometry::Pose2;

std::vector<Pose2> edge(const Pose2& a, const Pose2& b) { return {a, b}; }

TEST(TreeTest, StartsWithTheRootAtTheGoal) {
  const Tree t({9, 5, 0});
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t.node(t.root()).pose, (Pose2{9, 5, 0}));
  EXPECT_EQ(t.node(t.root()).parent, kNoNode);
  EXPECT_EQ(t.node(t.root()).cost, 0.0);
}

TEST(TreeTest, AddAccumulatesCostAlongTheBranch) {
  Tree t({0, 0, 0});
  const NodeId a = t.add({1, 0, 0}, t.root(), 1.5, edge({1, 0, 0}, {0, 0, 0}));
  const NodeId b = t.add({2, 0, 0}, a, 2.0, edge({2, 0, 0}, {1, 0, 0}));
  EXPECT_DOUBLE_EQ(t.node(b).cost, 3.5);
  EXPECT_EQ(t.branch(b), (std::vector<NodeId>{b, a, t.root()}));
  EXPECT_EQ(t.node(a).children, std::vector<NodeId>{b});
}

TEST(TreeTest, ReparentShiftsTheWholeSubtreeCost) {
  Tree t({0, 0, 0});
  const NodeId a = t.add({1, 0, 0}, t.root(), 5.0, {});
  const NodeId b = t.add({2, 0, 0}, t.root(), 1.0, {});
  const NodeId c = t.add({3, 0, 0}, a, 1.0, {});
  const NodeId d = t.add({4, 0, 0}, c, 1.0, {});
  t.reparent(a, b, 1.0, edge({1, 0, 0}, {2, 0, 0}));
  EXPECT_EQ(t.node(a).parent, b);
  EXPECT_DOUBLE_EQ(t.node(a).cost, 2.0);
  EXPECT_DOUBLE_EQ(t.node(c).cost, 3.0);
  EXPECT_DOUBLE_EQ(t.node(d).cost, 4.0);
  EXPECT_EQ(t.node(a).edge.size(), 2u);
  EXPECT_TRUE(t.node(t.root()).children == (std::vector<NodeId>{b}));
  EXPECT_EQ(t.node(b).children, std::vector<NodeId>{a});
}

TEST(TreeTest, RefusesCyclesTheRootAndBadIds) {
  Tree t({0, 0, 0});
  const NodeId a = t.add({1, 0, 0}, t.root(), 1.0, {});
  const NodeId b = t.add({2, 0, 0}, a, 1.0, {});
  EXPECT_THROW(t.reparent(a, b, 1.0, {}), std::invalid_argument);  // b is below a.
  EXPECT_THROW(t.reparent(t.root(), a, 1.0, {}), std::invalid_argument);
  EXPECT_THROW(t.add({3, 0, 0}, 42, 1.0, {}), std::invalid_argument);
  EXPECT_THROW(t.add({3, 0, 0}, a, 0.0, {}), std::invalid_argument);
  EXPECT_THROW(t.add({3, 0, 0}, a, NAN, {}), std::invalid_argument);
  EXPECT_THROW(t.branch(99), std::invalid_argument);
  // Nothing changed.
  EXPECT_EQ(t.size(), 3u);
  EXPECT_EQ(t.node(a).parent, t.root());
}

}  // namespace
}  // namespace conav::planning
