#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "server/core/geometry/map.h"
#include "server/core/planning/tree.h"

namespace conav::planning {

/// The tree's nodes bucketed by position on a uniform grid over the map's bounds: the
/// planner's positional neighbour queries (k nearest, all within a radius) in the few cells
/// they can reach. It replaced OMPL's GNAT there, which answered the same queries (the same
/// sets, in the same ascending order) through a std::function distance and a metric tree
/// built for spaces without coordinates; the grid needs neither, and the study grows a tree
/// per trial. Distances are sqrt(dx^2 + dy^2), as the GNAT's were, so the planner's choices
/// (and every tree) stay bit for bit the same (the planner sorts what it needs in order).
class PositionGrid {
 public:
  /// A (distance, node) pair of a query's answer.
  using Neighbour = std::pair<double, NodeId>;

  /// `cell_m` > 0; positions outside `bounds` go to the border cells (still found). Every
  /// coordinate given must be finite.
  PositionGrid(const geometry::Bounds& bounds, double cell_m);

  void clear();
  void add(NodeId id, double x, double y);
  std::size_t size() const { return size_; }

  /// The `k` nodes nearest to (x, y) (all of them when there are fewer), ascending by
  /// distance, ties by id.
  void nearest_k(double x, double y, std::size_t k, std::vector<Neighbour>& out) const;
  /// Every node within `radius` of (x, y) (distance <= radius), in no particular order.
  void nearest_r(double x, double y, double radius, std::vector<Neighbour>& out) const;

 private:
  int column(double x) const;
  int row(double y) const;
  /// Appends every node of cell (i, j) with its distance to (x, y).
  void scan(int i, int j, double x, double y, std::vector<Neighbour>& out) const;

  geometry::Bounds bounds_;
  double cell_m_;
  int columns_;
  int rows_;
  std::vector<std::vector<NodeId>> cells_;
  std::vector<std::pair<double, double>> positions_;  ///< By node id.
  std::size_t size_ = 0;
};

}  // namespace conav::planning
