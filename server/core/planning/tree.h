#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "server/core/geometry/pose2.h"

namespace conav::planning {

/// Index of a node in a Tree; the root is node 0.
using NodeId = std::uint32_t;
inline constexpr NodeId kNoNode = static_cast<NodeId>(-1);

/// One node of a tree rooted at the goal. The robot travels from a node to its parent.
struct TreeNode {
  geometry::Pose2 pose;
  NodeId parent = kNoNode;  ///< kNoNode for the root only.
  /// Cost to go to the root: cost(parent) + Dist(pose -> parent pose) (seed eq. (3)).
  double cost = 0.0;
  /// Steering trajectory from this node's pose to its parent's pose: front() is `pose`,
  /// back() is the parent's pose. Empty for the root.
  std::vector<geometry::Pose2> edge;
  std::vector<NodeId> children;
};

/// A tree rooted at the goal x_f (seed §III-D), grown by the planner. Rewiring keeps every
/// cost consistent: changing a node's parent updates the costs of its whole subtree.
class Tree {
 public:
  /// Starts a tree whose root (node 0, cost 0, no edge) is `goal`.
  explicit Tree(const geometry::Pose2& goal);

  std::size_t size() const { return nodes_.size(); }
  const TreeNode& node(NodeId id) const { return nodes_[id]; }
  std::span<const TreeNode> nodes() const { return nodes_; }
  NodeId root() const { return 0; }

  /// Adds a leaf whose parent is `parent`, at cost(parent) + `edge_cost`, with trajectory
  /// `edge` (moved in). Returns its id.
  /// @throws std::invalid_argument for an unknown parent or a non-positive edge cost.
  NodeId add(const geometry::Pose2& pose, NodeId parent, double edge_cost,
             std::vector<geometry::Pose2> edge);

  /// Makes `parent` the new parent of `id` (RRT* rewiring) with the given edge cost and
  /// trajectory; updates the costs of `id` and all its descendants.
  /// @throws std::invalid_argument for the root, unknown ids, or a parent inside id's subtree.
  void reparent(NodeId id, NodeId parent, double edge_cost, std::vector<geometry::Pose2> edge);

  /// The node ids from `from` to the root, both included.
  std::vector<NodeId> branch(NodeId from) const;

 private:
  bool is_ancestor(NodeId ancestor, NodeId id) const;

  std::vector<TreeNode> nodes_;
  std::vector<NodeId> stack_;  ///< Scratch for subtree walks, kept to avoid reallocation.
};

}  // namespace conav::planning
