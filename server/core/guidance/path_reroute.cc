#include "server/core/guidance/path_reroute.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace conav::guidance {
namespace {

bool blocking(const MovingCircle& o, const RerouteParams& p) {
  return o.velocity_mps.norm() <= p.moving_mps;
}

double ring_m(const MovingCircle& o, const RerouteParams& p) {
  const double r = o.radius_m + p.robot_radius_m;
  return std::sqrt(r * r + p.d_safe_m2) + p.extra_ring_m;
}

bool inside_a_ring(const Eigen::Vector2d& q, std::span<const MovingCircle> obstacles,
                   const RerouteParams& p) {
  for (const MovingCircle& o : obstacles) {
    if (blocking(o, p) && (q - o.center).norm() < ring_m(o, p)) return true;
  }
  return false;
}

/// The segment a-b passes inside a ring.
bool segment_blocked(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                     std::span<const MovingCircle> obstacles, const RerouteParams& p) {
  const Eigen::Vector2d d = b - a;
  const double len2 = d.squaredNorm();
  for (const MovingCircle& o : obstacles) {
    if (!blocking(o, p)) continue;
    const double t = len2 > 0.0 ? std::clamp((o.center - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    if ((a + t * d - o.center).norm() < ring_m(o, p)) return true;
  }
  return false;
}

}  // namespace

// horizon_m + reach_m: what the path ahead was checked over, from a node up to reach_m away.
bool branch_blocked(const planning::Tree& tree, planning::NodeId node,
                    std::span<const MovingCircle> obstacles, const RerouteParams& p) {
  const double horizon = p.horizon_m + p.reach_m;
  double length = 0.0;
  Eigen::Vector2d prev = tree.node(node).pose.position();
  for (planning::NodeId j = node; j != planning::kNoNode && length <= horizon;
       j = tree.node(j).parent) {
    for (const geometry::Pose2& q : tree.node(j).edge) {
      length += (q.position() - prev).norm();
      prev = q.position();
      if (inside_a_ring(prev, obstacles, p)) return true;
      if (length > horizon) return false;
    }
  }
  return false;
}

bool path_ahead_blocked(const TreePath& path, std::size_t from,
                        std::span<const MovingCircle> obstacles, const RerouteParams& p) {
  double length = 0.0;
  for (std::size_t i = from; i < path.size() && length <= p.horizon_m; ++i) {
    if (i > from) length += (path.point(i) - path.point(i - 1)).norm();
    if (inside_a_ring(path.point(i), obstacles, p)) return true;
  }
  return false;
}

planning::NodeId branch_around(const planning::Tree& tree, const Eigen::Vector2d& x,
                               std::span<const MovingCircle> obstacles, const RerouteParams& p) {
  planning::NodeId best = planning::kNoNode;
  double best_score = std::numeric_limits<double>::infinity();
  for (planning::NodeId j = 0; j < tree.size(); ++j) {
    const planning::TreeNode& n = tree.node(j);
    const double reach = (n.pose.position() - x).norm();
    if (n.parent == planning::kNoNode || reach > p.reach_m) continue;
    if (reach + n.cost >= best_score) continue;  // Cheap test first.
    if (segment_blocked(x, n.pose.position(), obstacles, p)) continue;
    if (branch_blocked(tree, j, obstacles, p)) continue;
    best = j;
    best_score = reach + n.cost;
  }
  return best;
}

}  // namespace conav::guidance
