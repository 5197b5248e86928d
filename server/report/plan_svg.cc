#include "server/report/plan_svg.h"

#include "server/report/scene_svg.h"

namespace conav::report {

std::string plan_svg(const geometry::Scenario& scenario, const planning::PlannedTree& tree,
                     double clearance_m) {
  Scene scene{scenario.map,
              clearance_m,
              {},
              tree.path(),
              {},
              scenario.start.position(),
              scenario.goal.position()};
  scene.tree_edges.reserve(tree.tree().size());
  for (const planning::TreeNode& n : tree.tree().nodes()) {
    if (!n.edge.empty()) scene.tree_edges.push_back(n.edge);
  }
  return scene_svg(scene);
}

}  // namespace conav::report
