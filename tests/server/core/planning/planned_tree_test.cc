#include "server/core/planning/planned_tree.h"

#include <gtest/gtest.h>

namespace conav::planning {
namespace {

using geometry::Pose2;

// root(0) <- a(1) <- b(2), and c(3) on another branch of the root.
Tree small_tree() {
  Tree t({0, 0, 0});
  const NodeId a = t.add({1, 0, 0}, t.root(), 1.0, {{1, 0, 0}, {0.5, 0, 0}, {0, 0, 0}});
  t.add({2, 0, 0}, a, 1.0, {{2, 0, 0}, {1.5, 0, 0}, {1, 0, 0}});
  t.add({0, 1, 0}, t.root(), 1.0, {{0, 1, 0}, {0, 0, 0}});
  return t;
}

TEST(PlannedTreeTest, PathConcatenatesEdgesWithEachJointOnce) {
  const PlannedTree pt(small_tree(), 2);
  ASSERT_TRUE(pt.has_path());
  const std::vector<Pose2> expected{{2, 0, 0}, {1.5, 0, 0}, {1, 0, 0}, {0.5, 0, 0}, {0, 0, 0}};
  EXPECT_EQ(pt.path(), expected);
  EXPECT_DOUBLE_EQ(pt.path_length_m(), 2.0);
  EXPECT_DOUBLE_EQ(pt.path_cost(), 2.0);
  EXPECT_EQ(pt.path_from(3), (std::vector<Pose2>{{0, 1, 0}, {0, 0, 0}}));
  EXPECT_EQ(pt.path_from(0), (std::vector<Pose2>{{0, 0, 0}}));
}

TEST(PlannedTreeTest, WithoutAStartThereIsNoPath) {
  const PlannedTree pt(small_tree(), kNoNode);
  EXPECT_FALSE(pt.has_path());
  EXPECT_TRUE(pt.path().empty());
  EXPECT_EQ(pt.path_cost(), 0.0);
  EXPECT_GT(pt.memory_bytes(), 0u);
}

TEST(PlannedTreeTest, RejectsAStartOutsideTheTree) {
  EXPECT_THROW(PlannedTree(small_tree(), 17), std::invalid_argument);
}

}  // namespace
}  // namespace conav::planning
