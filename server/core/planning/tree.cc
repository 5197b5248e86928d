#include "server/core/planning/tree.h"

#include <algorithm>
#include <cmath>

#include "server/core/common/check.h"

namespace conav::planning {

Tree::Tree(const geometry::Pose2& goal) { nodes_.push_back(TreeNode{goal, kNoNode, 0.0, {}, {}}); }

NodeId Tree::add(const geometry::Pose2& pose, NodeId parent, double edge_cost,
                 std::vector<geometry::Pose2> edge) {
  CONAV_THROW_UNLESS(parent < nodes_.size(), "tree: unknown parent " << parent);
  CONAV_THROW_UNLESS(std::isfinite(edge_cost) && edge_cost > 0.0,
                     "tree: edge cost must be finite and > 0, got " << edge_cost);
  const auto id = static_cast<NodeId>(nodes_.size());
  const double cost = nodes_[parent].cost + edge_cost;
  nodes_.push_back(TreeNode{pose, parent, cost, std::move(edge), {}});
  nodes_[parent].children.push_back(id);
  return id;
}

bool Tree::is_ancestor(NodeId ancestor, NodeId id) const {
  for (NodeId n = id; n != kNoNode; n = nodes_[n].parent) {
    if (n == ancestor) return true;
  }
  return false;
}

void Tree::reparent(NodeId id, NodeId parent, double edge_cost, std::vector<geometry::Pose2> edge) {
  CONAV_THROW_UNLESS(id < nodes_.size() && parent < nodes_.size(),
                     "tree: unknown node " << id << " or parent " << parent);
  CONAV_THROW_UNLESS(id != root(), "tree: the root has no parent");
  CONAV_THROW_UNLESS(std::isfinite(edge_cost) && edge_cost > 0.0,
                     "tree: edge cost must be finite and > 0, got " << edge_cost);
  CONAV_THROW_UNLESS(!is_ancestor(id, parent), "tree: node " << parent << " lies in the subtree of "
                                                             << id
                                                             << "; reparenting would make a cycle");
  std::vector<NodeId>& siblings = nodes_[nodes_[id].parent].children;
  siblings.erase(std::find(siblings.begin(), siblings.end(), id));
  nodes_[parent].children.push_back(id);
  TreeNode& n = nodes_[id];
  n.parent = parent;
  n.edge = std::move(edge);
  const double delta = nodes_[parent].cost + edge_cost - n.cost;
  // Every cost below id shifts by the same amount: cost is a sum along the branch.
  stack_.assign(1, id);
  while (!stack_.empty()) {
    const NodeId m = stack_.back();
    stack_.pop_back();
    nodes_[m].cost += delta;
    stack_.insert(stack_.end(), nodes_[m].children.begin(), nodes_[m].children.end());
  }
}

std::vector<NodeId> Tree::branch(NodeId from) const {
  CONAV_THROW_UNLESS(from < nodes_.size(), "tree: unknown node " << from);
  std::vector<NodeId> ids;
  for (NodeId n = from; n != kNoNode; n = nodes_[n].parent) {
    ids.push_back(n);
    CONAV_INVARIANT(ids.size() <= nodes_.size(), "parent links form no cycle");
  }
  return ids;
}

}  // namespace conav::planning
