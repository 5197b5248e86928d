#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "server/core/planning/planned_tree.h"

namespace conav::guidance {

/// A suggested path P: the branch of a shared tree from one node to the root, seen as the
/// polyline of its edge trajectories concatenated (each joint once), without copying them.
/// Its buffers are reserved for the deepest possible branch when it is built, so assign()
/// never allocates: switching paths (Algorithm 3) is safe on the guidance hot path.
class TreePath {
 public:
  /// An empty path over `tree` (which must outlive it), with room for any branch.
  explicit TreePath(const planning::Tree& tree);

  /// Makes P the branch from `node` to the root.
  void assign(planning::NodeId node);

  /// The node the branch starts at: the path's id.
  planning::NodeId first_node() const { return nodes_.empty() ? planning::kNoNode : nodes_[0]; }
  /// True when `node`'s edge is part of the path.
  bool contains(planning::NodeId node) const;
  /// Number of polyline points.
  std::size_t size() const { return offsets_.empty() ? 0 : offsets_.back(); }
  Eigen::Vector2d point(std::size_t i) const;

  struct Nearest {
    std::size_t index = 0;
    double distance_m = 0.0;
  };
  /// argmin_{i >= from} |x - P_i| and its distance (Algorithm 2, lines 2 and 6); the path
  /// must not be empty and `from` is clamped to it. Exact: a scan that passes over every
  /// edge none of whose points can be nearer than the best so far (its first point's distance
  /// less the edge's polyline length: the triangle inequality), so a pilot on the path looks
  /// at the edges near the robot, not at every point to the goal.
  Nearest nearest(const Eigen::Vector2d& x, std::size_t from = 0) const;

  /// The polyline as poses (allocates: for display and tests).
  std::vector<geometry::Pose2> poses() const;

 private:
  /// The edge of nodes_[k] contributes points [skip(k), edge.size()).
  std::size_t skip(std::size_t k) const { return k == 0 ? 0 : 1; }

  const planning::Tree* tree_;
  std::vector<planning::NodeId> nodes_;
  /// offsets_[k] = polyline points before nodes_[k]'s edge; one extra entry at the end.
  std::vector<std::size_t> offsets_;
  /// edge_length_[k] = the polyline length of nodes_[k]'s edge (m).
  std::vector<double> edge_length_;
};

}  // namespace conav::guidance
