#include "server/report/scene_svg.h"

#include <algorithm>

#include "server/report/svg_canvas.h"

namespace conav::report {

std::string scene_svg(const Scene& s) {
  const geometry::Bounds& b = s.map.bounds;
  SvgCanvas svg(b, 700.0 / std::max(b.width_m(), b.height_m()));
  svg.rect(b, R"(fill="none" stroke="black" stroke-width="1.5")");
  for (const geometry::Circle& c : s.map.obstacles) {
    svg.circle(c.center, c.radius_m, R"(fill="#9a9a9a" stroke="none")");
    if (s.ring_m > 0.0) {
      svg.circle(c.center, c.radius_m + s.ring_m,
                 R"(fill="none" stroke="#d62728" stroke-width="1")");
    }
  }
  for (const auto& edge : s.tree_edges) {
    svg.polyline(edge, R"(stroke="#1f77b4" stroke-width="0.5" stroke-opacity="0.7")");
  }
  if (!s.path.empty()) {
    svg.polyline(s.path, R"(stroke="black" stroke-width="2.5" stroke-dasharray="8,5")");
  }
  if (!s.track.empty()) svg.polyline(s.track, R"(stroke="#2ca02c" stroke-width="2.5")");
  if (s.start) svg.dot(*s.start, 6.0, "#1f3fb4");
  if (s.goal) svg.cross(*s.goal, 8.0, "#d62728");
  return svg.str();
}

}  // namespace conav::report
