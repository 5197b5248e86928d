#include "server/report/plan_svg.h"

#include "server/report/svg_canvas.h"

namespace conav::report {

std::string plan_svg(const geometry::Scenario& scenario, const planning::PlannedTree& tree,
                     double clearance_m) {
  const geometry::Map& map = scenario.map;
  // About 700 px across, whatever the map's size.
  SvgCanvas svg(map.bounds, 700.0 / std::max(map.bounds.width_m(), map.bounds.height_m()));
  svg.rect(map.bounds, R"(fill="none" stroke="black" stroke-width="1.5")");
  for (const geometry::Circle& c : map.obstacles) {
    svg.circle(c.center, c.radius_m, R"(fill="#9a9a9a" stroke="none")");
    svg.circle(c.center, c.radius_m + clearance_m,
               R"(fill="none" stroke="#d62728" stroke-width="1")");
  }
  for (const planning::TreeNode& n : tree.tree().nodes()) {
    svg.polyline(n.edge, R"(stroke="#1f77b4" stroke-width="0.5" stroke-opacity="0.7")");
  }
  svg.polyline(tree.path(), R"(stroke="black" stroke-width="2.5" stroke-dasharray="8,5")");
  svg.dot(scenario.start.position(), 6.0, "#1f3fb4");
  svg.cross(scenario.goal.position(), 8.0, "#d62728");
  return svg.str();
}

}  // namespace conav::report
