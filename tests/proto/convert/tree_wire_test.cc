#include "proto/convert/tree_wire.h"

#include <gtest/gtest.h>

namespace conav::convert {
namespace {

TEST(TreeWireTest, TheRootHasNoParentAndTheStartNodeIsSet) {
  planning::Tree t({9, 5, 0});
  const auto a = t.add({8, 5, 0}, t.root(), 1.0, {{8, 5, 0}, {9, 5, 0}});
  const auto b = t.add({7, 5, 0}, a, 2.0, {{7, 5, 0}, {8, 5, 0}});
  const planning::PlannedTree tree(std::move(t), b);
  v1::TreeResponse out;
  fill(tree, tree.path(), &out);
  ASSERT_EQ(out.nodes_size(), 3);
  EXPECT_FALSE(out.nodes(0).has_parent());
  ASSERT_TRUE(out.nodes(1).has_parent());
  EXPECT_EQ(out.nodes(1).parent(), 0u);  // The root's id is 0: a real parent.
  EXPECT_EQ(out.nodes(2).parent(), a);
  EXPECT_EQ(out.nodes(2).cost(), 3.0);  // Its edge and its parent's.
  EXPECT_EQ(out.nodes(2).edge_size(), 2);
  ASSERT_TRUE(out.has_start_node());
  EXPECT_EQ(out.start_node(), b);
  EXPECT_EQ(out.path_size(), static_cast<int>(tree.path().size()));

  planning::Tree lone({1, 1, 0});
  const planning::PlannedTree no_path(std::move(lone), planning::kNoNode);
  v1::TreeResponse none;
  fill(no_path, {}, &none);
  EXPECT_FALSE(none.has_start_node());
}

}  // namespace
}  // namespace conav::convert
