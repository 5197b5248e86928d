#include "tests/support/tree_invariants.h"

#include <cmath>
#include <sstream>

#include "server/core/planning/collision_checker.h"
#include "server/core/planning/egopolar.h"

namespace conav::testing {

std::vector<NodeView> view_of(const planning::Tree& tree) {
  std::vector<NodeView> out;
  for (const planning::TreeNode& n : tree.nodes()) {
    out.push_back(
        NodeView{n.pose, n.parent == planning::kNoNode ? -1 : long{n.parent}, n.cost, n.edge});
  }
  return out;
}

namespace {

double gap(const geometry::Pose2& a, const geometry::Pose2& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

}  // namespace

std::vector<std::string> tree_violations(const std::vector<NodeView>& nodes,
                                         const geometry::Scenario& scenario,
                                         const planning::PlannerParams& params, long start_node,
                                         const std::vector<geometry::Pose2>& path) {
  std::vector<std::string> bad;
  const auto say = [&](auto&&... parts) {
    std::ostringstream s;
    (s << ... << parts);
    if (bad.size() < 20) bad.push_back(s.str());
  };
  if (nodes.empty()) {
    say("the tree is empty");
    return bad;
  }
  const planning::CollisionChecker checker(scenario.map, params.clearance_m);
  const double step = params.steering.step_m + 1e-9;
  const long n = static_cast<long>(nodes.size());
  if (nodes[0].parent != -1) say("node 0 is not the root");
  if (!(nodes[0].pose == scenario.goal)) say("the root is not at the goal");
  if (nodes[0].cost != 0.0) say("the root's cost is ", nodes[0].cost);
  if (!nodes[0].edge.empty()) say("the root has an edge");
  for (long id = 1; id < n; ++id) {
    const NodeView& v = nodes[id];
    if (v.parent < 0 || v.parent >= n) {
      say("node ", id, " has parent ", v.parent, " outside the tree");
      continue;
    }
    long hops = 0;
    for (long k = id; k != 0 && hops <= n; k = nodes[k].parent, ++hops) {
      if (nodes[k].parent < 0 || nodes[k].parent >= n) break;
    }
    if (hops > n) say("node ", id, " does not reach the root (cycle)");
    const NodeView& p = nodes[v.parent];
    const double expected =
        p.cost + planning::park_kuipers_distance(v.pose, p.pose, params.steering.metric);
    if (std::abs(v.cost - expected) > 1e-6 * (1.0 + expected)) {
      say("node ", id, " cost ", v.cost, " != cost(parent) + Dist(node -> parent) = ", expected);
    }
    if (v.edge.size() < 2) {
      say("node ", id, " has an edge of ", v.edge.size(), " points");
      continue;
    }
    if (!(v.edge.front() == v.pose)) say("node ", id, "'s edge does not start at its pose");
    if (gap(v.edge.back(), p.pose) > params.steering.tolerance_m) {
      say("node ", id, "'s edge ends ", gap(v.edge.back(), p.pose), " m from its parent");
    }
    for (std::size_t k = 1; k < v.edge.size(); ++k) {
      if (gap(v.edge[k - 1], v.edge[k]) > step) {
        say("node ", id, "'s edge has a ", gap(v.edge[k - 1], v.edge[k]), " m gap at ", k);
        break;
      }
    }
    if (!checker.is_free(v.edge)) say("node ", id, "'s edge is not collision-free");
  }
  if (start_node >= 0) {
    if (start_node >= n) {
      say("start node ", start_node, " is outside the tree");
    } else if (!(nodes[start_node].pose == scenario.start)) {
      say("the start node is not at the start pose");
    }
    if (path.size() < 2) {
      say("the path has ", path.size(), " points");
    } else {
      if (!(path.front() == scenario.start)) say("the path does not start at the start");
      if (!(path.back() == scenario.goal)) say("the path does not end at the goal");
      for (std::size_t k = 1; k < path.size(); ++k) {
        if (gap(path[k - 1], path[k]) > step) {
          say("the path has a ", gap(path[k - 1], path[k]), " m gap at point ", k);
          break;
        }
      }
    }
  }
  return bad;
}

}  // namespace conav::testing
