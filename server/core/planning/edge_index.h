#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "server/core/planning/tree.h"

namespace conav::planning {

/// A k-d tree (nanoflann) over the points of every edge trajectory of a finished tree, each
/// tagged with the node whose edge it belongs to. It answers Algorithm 3's question, "which
/// branch of the tree passes nearest to the robot?", in logarithmic time instead of a scan of
/// every edge. Queries allocate nothing and may run concurrently (the index is immutable).
class EdgeIndex {
 public:
  /// The nearest edge point to a query.
  struct Hit {
    NodeId node = kNoNode;    ///< Owner of the edge; kNoNode when the tree has no edge.
    std::uint32_t point = 0;  ///< Index of the point within node(node).edge.
    double distance_m = 0.0;
  };

  /// Indexes every point of every edge of `tree`. The index does not keep a reference to it.
  explicit EdgeIndex(const Tree& tree);
  ~EdgeIndex();
  EdgeIndex(EdgeIndex&&) noexcept;
  EdgeIndex& operator=(EdgeIndex&&) noexcept;

  Hit nearest(const Eigen::Vector2d& p) const;
  std::size_t num_points() const;
  /// Heap bytes held by the points, their tags and the k-d tree.
  std::size_t memory_bytes() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace conav::planning
