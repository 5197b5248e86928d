#include "server/core/planning/entry_node.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "server/core/planning/collision_checker.h"
#include "server/core/planning/steering_law.h"

namespace conav::planning {

NodeId find_entry_node(const PlannedTree& tree, const geometry::Map& map,
                       const geometry::Pose2& start, const PlannerParams& params) {
  const Tree& t = tree.tree();
  struct Candidate {
    NodeId id;
    double dist;
    double total;
  };
  std::vector<Candidate> candidates;
  for (NodeId id = 0; id < t.size(); ++id) {
    const geometry::Pose2& p = t.node(id).pose;
    if (std::hypot(p.x - start.x, p.y - start.y) > params.max_extend_m) continue;
    const double d = park_kuipers_distance(start, p, params.steering.metric);
    candidates.push_back({id, d, t.node(id).cost + d});
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return a.total != b.total ? a.total < b.total : a.id < b.id;
  });
  const CollisionChecker checker(map, params.clearance_m);
  const SteeringLaw law(params.steering);
  std::vector<geometry::Pose2> trajectory;
  for (const Candidate& c : candidates) {
    if (c.dist == 0.0) return c.id;  // The start is a node already.
    if (law.steer(start, t.node(c.id).pose, trajectory).reached && checker.is_free(trajectory)) {
      return c.id;
    }
  }
  return kNoNode;
}

}  // namespace conav::planning
