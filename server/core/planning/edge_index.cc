#include "server/core/planning/edge_index.h"

#include <cmath>

#include <nanoflann.hpp>

namespace conav::planning {
namespace {

/// Point cloud in nanoflann's dataset-adaptor shape.
struct EdgeCloud {
  std::vector<Eigen::Vector2d> points;
  std::vector<NodeId> owner;
  std::vector<std::uint32_t> index_in_edge;

  std::size_t kdtree_get_point_count() const { return points.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return points[i][dim]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox& /*bb*/) const {
    return false;  // Let nanoflann compute it.
  }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, EdgeCloud>,
                                                   EdgeCloud, 2, std::uint32_t>;

}  // namespace

struct EdgeIndex::Impl {
  EdgeCloud cloud;
  // Declared after the cloud it refers to, so it is destroyed first.
  std::unique_ptr<KdTree> kd;
};

EdgeIndex::EdgeIndex(const Tree& tree) : impl_(std::make_unique<Impl>()) {
  EdgeCloud& c = impl_->cloud;
  std::size_t total = 0;
  for (const TreeNode& n : tree.nodes()) total += n.edge.size();
  c.points.reserve(total);
  c.owner.reserve(total);
  c.index_in_edge.reserve(total);
  for (NodeId id = 0; id < tree.size(); ++id) {
    const auto& edge = tree.node(id).edge;
    for (std::uint32_t k = 0; k < edge.size(); ++k) {
      c.points.push_back(edge[k].position());
      c.owner.push_back(id);
      c.index_in_edge.push_back(k);
    }
  }
  impl_->kd = std::make_unique<KdTree>(2, c, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  impl_->kd->buildIndex();
}

EdgeIndex::~EdgeIndex() = default;
EdgeIndex::EdgeIndex(EdgeIndex&&) noexcept = default;
EdgeIndex& EdgeIndex::operator=(EdgeIndex&&) noexcept = default;

EdgeIndex::Hit EdgeIndex::nearest(const Eigen::Vector2d& p) const {
  const EdgeCloud& c = impl_->cloud;
  if (c.points.empty()) return Hit{};
  std::uint32_t index = 0;
  double distance_sq = 0.0;
  nanoflann::KNNResultSet<double, std::uint32_t> result(1);
  result.init(&index, &distance_sq);
  const double query[2] = {p.x(), p.y()};
  impl_->kd->findNeighbors(result, query, nanoflann::SearchParams());
  return Hit{c.owner[index], c.index_in_edge[index], std::sqrt(distance_sq)};
}

std::size_t EdgeIndex::num_points() const { return impl_->cloud.points.size(); }

std::size_t EdgeIndex::memory_bytes() const {
  const EdgeCloud& c = impl_->cloud;
  return c.points.capacity() * sizeof(Eigen::Vector2d) + c.owner.capacity() * sizeof(NodeId) +
         c.index_in_edge.capacity() * sizeof(std::uint32_t) + impl_->kd->usedMemory(*impl_->kd);
}

}  // namespace conav::planning
