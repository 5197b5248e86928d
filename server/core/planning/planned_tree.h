#pragma once

#include <vector>

#include "server/core/geometry/pose2.h"
#include "server/core/planning/edge_index.h"
#include "server/core/planning/tree.h"

namespace conav::planning {

/// A finished tree, immutable once built and shared between sessions
/// (std::shared_ptr<const PlannedTree>): every node, parent, cost and edge trajectory, the
/// suggested path P from x(t0) to x_f, and the spatial index over all edge points that
/// Algorithm 3 searches.
class PlannedTree {
 public:
  /// Takes the tree; `start` is the node at x(t0), or kNoNode when it was not connected.
  /// @throws std::invalid_argument for a start id outside the tree.
  PlannedTree(Tree tree, NodeId start);

  const Tree& tree() const { return tree_; }
  NodeId start_node() const { return start_; }
  bool has_path() const { return start_ != kNoNode; }

  /// The suggested path P: the edge trajectories from x(t0) to the root, concatenated (each
  /// joint once), as a polyline of poses; empty without a path.
  const std::vector<geometry::Pose2>& path() const { return path_; }
  /// The metric cost of the path: cost(start node).
  double path_cost() const;
  /// The length of the path polyline (m).
  double path_length_m() const;

  /// The branch from `node` to the root as a polyline (Algorithm 3, lines 15-21).
  std::vector<geometry::Pose2> path_from(NodeId node) const;

  const EdgeIndex& edge_index() const { return index_; }

  /// Heap and object bytes of the nodes, their edges and child lists, the path and the index.
  std::size_t memory_bytes() const;

 private:
  Tree tree_;
  NodeId start_;
  std::vector<geometry::Pose2> path_;
  EdgeIndex index_;
};

/// Length (m) of a polyline of poses.
double polyline_length_m(const std::vector<geometry::Pose2>& polyline);

}  // namespace conav::planning
