#include "server/core/guidance/tree_path.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "server/core/common/check.h"

namespace conav::guidance {

TreePath::TreePath(const planning::Tree& tree) : tree_(&tree) {
  nodes_.reserve(tree.size());
  offsets_.reserve(tree.size() + 1);
  edge_length_.reserve(tree.size());
}

void TreePath::assign(planning::NodeId node) {
  CONAV_THROW_UNLESS(node < tree_->size(), "path: unknown node " << node);
  nodes_.clear();
  offsets_.clear();
  edge_length_.clear();
  offsets_.push_back(0);
  for (planning::NodeId n = node; n != planning::kNoNode; n = tree_->node(n).parent) {
    const auto& edge = tree_->node(n).edge;
    if (edge.empty()) break;  // The root: its pose closes the previous edge.
    offsets_.push_back(offsets_.back() + edge.size() - skip(nodes_.size()));
    nodes_.push_back(n);
    double length = 0.0;
    for (std::size_t j = 1; j < edge.size(); ++j) {
      length += (edge[j].position() - edge[j - 1].position()).norm();
    }
    edge_length_.push_back(length);
  }
  if (nodes_.empty()) {  // The branch is the root alone: P is the goal point.
    nodes_.push_back(node);
    offsets_.push_back(1);
    edge_length_.push_back(0.0);
  }
}

bool TreePath::contains(planning::NodeId node) const {
  return std::find(nodes_.begin(), nodes_.end(), node) != nodes_.end();
}

Eigen::Vector2d TreePath::point(std::size_t i) const {
  CONAV_INVARIANT(i < size(), "callers clamp indices to the path");
  // The edge whose range holds i.
  const auto it = std::upper_bound(offsets_.begin(), offsets_.end(), i);
  const std::size_t k = static_cast<std::size_t>(it - offsets_.begin()) - 1;
  const auto& edge = tree_->node(nodes_[k]).edge;
  if (edge.empty()) return tree_->node(nodes_[k]).pose.position();
  return edge[i - offsets_[k] + skip(k)].position();
}

TreePath::Nearest TreePath::nearest(const Eigen::Vector2d& x, std::size_t from) const {
  CONAV_INVARIANT(size() > 0, "a tracked path is never empty");
  from = std::min(from, size() - 1);
  Nearest best{from, std::numeric_limits<double>::infinity()};
  double best_sq = best.distance_m;
  // Start at the edge holding `from`.
  const auto it = std::upper_bound(offsets_.begin(), offsets_.end(), from);
  const std::size_t first = static_cast<std::size_t>(it - offsets_.begin()) - 1;
  for (std::size_t k = first; k < nodes_.size(); ++k) {
    const auto& edge = tree_->node(nodes_[k]).edge;
    if (edge.empty()) {
      const double d = (tree_->node(nodes_[k]).pose.position() - x).squaredNorm();
      if (d < best_sq) {
        best_sq = d;
        best.index = offsets_[k];
      }
      continue;
    }
    if (k > first) {
      // Every point of this edge is within its length of its first point (the previous
      // edge's last): none can beat the best so far when that point is farther by more.
      constexpr double kRoundOffM = 1e-9;
      const double to_start = (edge.front().position() - x).norm();
      if (to_start - edge_length_[k] > std::sqrt(best_sq) + kRoundOffM) continue;
    }
    std::size_t index = std::max(offsets_[k], from);
    for (std::size_t j = index - offsets_[k] + skip(k); j < edge.size(); ++j, ++index) {
      const double d = (edge[j].position() - x).squaredNorm();
      if (d < best_sq) {
        best_sq = d;
        best.index = index;
      }
    }
  }
  best.distance_m = std::sqrt(best_sq);
  return best;
}

std::vector<geometry::Pose2> TreePath::poses() const {
  std::vector<geometry::Pose2> out;
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    const auto& edge = tree_->node(nodes_[k]).edge;
    if (edge.empty()) {
      out.push_back(tree_->node(nodes_[k]).pose);
      continue;
    }
    out.insert(out.end(), edge.begin() + static_cast<long>(skip(k)), edge.end());
  }
  return out;
}

}  // namespace conav::guidance
