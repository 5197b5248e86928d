#include "server/core/guidance/path_tracker.h"

#include <cmath>
#include <limits>

#include "server/core/common/check.h"

namespace conav::guidance {

using planning::kNoNode;
using planning::NodeId;

NodeId find_new_branch(const planning::PlannedTree& tree, const Eigen::Vector2d& x,
                       double d_curr_m) {
  const planning::EdgeIndex::Hit hit = tree.edge_index().nearest(x);
  return hit.node != kNoNode && hit.distance_m < d_curr_m ? hit.node : kNoNode;
}

NodeId find_new_branch_by_scan(const planning::Tree& tree, const Eigen::Vector2d& x,
                               double d_curr_m) {
  NodeId nearest = kNoNode;
  for (NodeId j = 0; j < tree.size(); ++j) {
    const planning::TreeNode& node = tree.node(j);
    if (node.parent == kNoNode) continue;
    double d = std::numeric_limits<double>::infinity();
    for (const geometry::Pose2& p : node.edge) d = std::min(d, (p.position() - x).norm());
    if (d < d_curr_m) {
      d_curr_m = d;
      nearest = j;
    }
  }
  return nearest;
}

namespace {

const planning::Tree& tree_with_path(const std::shared_ptr<const planning::PlannedTree>& tree,
                                     NodeId first_node) {
  CONAV_THROW_UNLESS(tree != nullptr, "path tracker: no tree");
  CONAV_THROW_UNLESS(first_node != kNoNode || tree->has_path(),
                     "path tracker: the tree has no path from the start");
  CONAV_THROW_UNLESS(first_node == kNoNode || first_node < tree->tree().size(),
                     "path tracker: node " << first_node << " is not in the tree");
  return tree->tree();
}

}  // namespace

PathTracker::PathTracker(std::shared_ptr<const planning::PlannedTree> tree,
                         std::size_t lookahead_points, double d_max_m, NodeId first_node)
    : tree_(std::move(tree)),
      lookahead_(lookahead_points),
      d_max_m_(d_max_m),
      path_(tree_with_path(tree_, first_node)),
      first_node_(first_node == kNoNode ? tree_->start_node() : first_node) {
  CONAV_THROW_UNLESS(std::isfinite(d_max_m_) && d_max_m_ > 0.0,
                     "path tracker: d_max must be > 0, got " << d_max_m_);
  reset();
}

void PathTracker::reset() {
  path_.assign(first_node_);
  progress_ = 0;
}

bool PathTracker::reroute(const Eigen::Vector2d& x, std::span<const MovingCircle> obstacles,
                          const RerouteParams& params) {
  blocking_.assign(obstacles.begin(), obstacles.end());
  reroute_params_ = params;
  if (!path_ahead_blocked(path_, progress_, obstacles, params)) return false;
  const NodeId branch = branch_around(tree_->tree(), x, obstacles, params);
  if (branch == kNoNode || branch == path_.first_node()) return false;
  path_.assign(branch);
  progress_ = path_.nearest(x).index;
  return true;
}

TempGoal PathTracker::update(const Eigen::Vector2d& x) {
  TempGoal g;
  TreePath::Nearest near = path_.nearest(x, progress_);  // Line 2, over P still ahead.
  g.distance_to_path_m = near.distance_m;
  if (near.distance_m > d_max_m_) {  // Lines 3-5: the pilot left P; look for a closer branch.
    const NodeId branch = find_new_branch(*tree_, x, near.distance_m);
    // Strictly closer, so never the part of P still ahead; the part behind is no new path.
    if (branch != kNoNode && !path_.contains(branch) &&
        (blocking_.empty() || !branch_blocked(tree_->tree(), branch, blocking_, reroute_params_))) {
      path_.assign(branch);
      g.new_path = true;
      near = path_.nearest(x);
    }
  }
  progress_ = near.index;
  g.nearest_index = near.index;  // Line 6.
  g.path_id = path_.first_node();
  // Lines 7-10: c points ahead of i_near, or x_f (P's last point) past the end.
  const std::size_t ahead = near.index + lookahead_;
  g.point_m = path_.point(ahead < path_.size() ? ahead : path_.size() - 1);
  return g;
}

}  // namespace conav::guidance
