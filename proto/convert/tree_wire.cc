#include "proto/convert/tree_wire.h"

#include "proto/convert/geometry_wire.h"

namespace conav::convert {

void fill(const planning::PlannedTree& tree, const std::vector<geometry::Pose2>& path,
          v1::TreeResponse* out) {
  const planning::Tree& t = tree.tree();
  out->mutable_nodes()->Reserve(static_cast<int>(t.size()));
  for (planning::NodeId id = 0; id < t.size(); ++id) {
    const planning::TreeNode& n = t.node(id);
    v1::TreeNode* node = out->add_nodes();
    node->set_id(id);
    *node->mutable_pose() = to_proto(n.pose);
    if (n.parent != planning::kNoNode) node->set_parent(n.parent);
    node->set_cost(n.cost);
    for (const geometry::Pose2& p : n.edge) *node->add_edge() = to_proto(p);
  }
  for (const geometry::Pose2& p : path) *out->add_path() = to_proto(p);
  if (tree.has_path()) out->set_start_node(tree.start_node());
}

}  // namespace conav::convert
