#include "server/core/planning/planned_tree.h"

#include <cmath>

#include "server/core/common/check.h"

namespace conav::planning {

double polyline_length_m(const std::vector<geometry::Pose2>& polyline) {
  double length = 0.0;
  for (std::size_t i = 1; i < polyline.size(); ++i) {
    length += std::hypot(polyline[i].x - polyline[i - 1].x, polyline[i].y - polyline[i - 1].y);
  }
  return length;
}

PlannedTree::PlannedTree(Tree tree, NodeId start)
    : tree_(std::move(tree)), start_(start), index_(tree_) {
  CONAV_THROW_UNLESS(
      start_ == kNoNode || start_ < tree_.size(),
      "planned tree: start node " << start_ << " is not in a tree of " << tree_.size() << " nodes");
  if (has_path()) path_ = path_from(start_);
}

std::vector<geometry::Pose2> PlannedTree::path_from(NodeId node) const {
  std::vector<geometry::Pose2> out;
  for (NodeId id : tree_.branch(node)) {
    const auto& edge = tree_.node(id).edge;
    if (edge.empty()) continue;  // The root.
    // Each edge starts where the previous one ended: keep the joint once.
    out.insert(out.end(), edge.begin() + (out.empty() ? 0 : 1), edge.end());
  }
  if (out.empty()) out.push_back(tree_.node(node).pose);  // The branch is the root alone.
  return out;
}

double PlannedTree::path_cost() const { return has_path() ? tree_.node(start_).cost : 0.0; }

double PlannedTree::path_length_m() const { return polyline_length_m(path_); }

std::size_t PlannedTree::memory_bytes() const {
  std::size_t bytes = sizeof(*this) + tree_.nodes().size() * sizeof(TreeNode);
  for (const TreeNode& n : tree_.nodes()) {
    bytes += n.edge.capacity() * sizeof(geometry::Pose2) + n.children.capacity() * sizeof(NodeId);
  }
  return bytes + path_.capacity() * sizeof(geometry::Pose2) + index_.memory_bytes();
}

}  // namespace conav::planning
