#include "server/report/trial_svg.h"

#include <cmath>
#include <sstream>

#include "server/core/geometry/distance_field.h"
#include "server/core/guidance/tree_path.h"
#include "server/report/grid_image.h"
#include "server/report/svg_canvas.h"

namespace conav::report {

std::string trial_svg(const sim::TrialEnvironment& env, const sim::TrialResult& trial,
                      const sim::StudyParams& params) {
  const geometry::Map& map = env.scenario.map;
  const double d_safe = params.guidance.cbf.d_safe_m2;
  SvgCanvas svg(map.bounds, 700.0 / std::max(map.bounds.width_m(), map.bounds.height_m()));
  if (map.grid) {  // The building under everything.
    const geometry::OccupancyGrid& g = map.grid->grid();
    svg.image(g.origin.position(), g.width * g.resolution_m, g.height * g.resolution_m,
              g.origin.theta, grid_png_data_uri(g), "");
  }
  svg.rect(map.bounds, R"(fill="none" stroke="black" stroke-width="1.5")");
  const double robot_r = params.guidance.cbf.robot_radius_m;
  const auto safe_ring = [&](const Eigen::Vector2d& c, double r) {
    svg.circle(c, std::sqrt((r + robot_r) * (r + robot_r) + d_safe),
               R"(fill="none" stroke="#d62728" stroke-width="1")");
  };
  for (const geometry::Circle& c : map.obstacles) {
    svg.circle(c.center, c.radius_m, R"(fill="#9a9a9a" stroke="none")");
    safe_ring(c.center, c.radius_m);
  }
  if (env.tree) {
    for (const planning::TreeNode& n : env.tree->tree().nodes()) {
      svg.polyline(n.edge, R"(stroke="#1f77b4" stroke-width="0.4" stroke-opacity="0.5")");
    }
    svg.polyline(env.tree->path(), R"(stroke="black" stroke-width="2.5" stroke-dasharray="9,5")");
    guidance::TreePath offered(env.tree->tree());
    for (planning::NodeId id : trial.trace.paths) {
      if (id == planning::kNoNode || id == env.tree->start_node()) continue;
      offered.assign(id);
      svg.polyline(offered.poses(), R"(stroke="black" stroke-width="2.5" stroke-dasharray="2,4")");
    }
  }
  if (env.dynamic) {
    const Eigen::Vector2d a = env.dynamic->start_m, b = env.dynamic->swing_end();
    svg.line(a, b, R"(stroke="#ff7f0e" stroke-width="3" stroke-dasharray="4,3")");
    svg.circle(a, env.dynamic->radius_m, R"(fill="#ff7f0e" fill-opacity="0.3" stroke="none")");
    // Where it was at the end of the trial (at a collision, what the robot hit).
    const Eigen::Vector2d last = trial.trace.dynamic.empty() ? a : trial.trace.dynamic.back();
    svg.circle(last, env.dynamic->radius_m, R"(fill="#ff7f0e" fill-opacity="0.9" stroke="none")");
    safe_ring(last, env.dynamic->radius_m);
  }
  for (const geometry::Circle& c : env.unknown) {
    svg.circle(c.center, c.radius_m, R"(fill="#8c564b" stroke="none")");
    svg.circle(c.center, std::sqrt(c.radius_m * c.radius_m + params.sim.pilot_d_safe_m2),
               R"(fill="none" stroke="#8c564b" stroke-width="1" stroke-dasharray="3,3")");
  }
  std::vector<geometry::Pose2> robot;
  for (const Eigen::Vector2d& p : trial.trace.robot) robot.push_back({p.x(), p.y(), 0.0});
  svg.polyline(robot, R"(stroke="#2ca02c" stroke-width="2.5")");
  // The unicycle's heading every second, and where the shield changed the pilot's command.
  const bool unicycle = params.robot.kind == sim::RobotKind::kUnicycle;
  for (std::size_t i = 0;
       unicycle && i < trial.trace.headings.size() && i < trial.trace.robot.size(); i += 20) {
    const Eigen::Vector2d& p = trial.trace.robot[i];
    const double th = trial.trace.headings[i];
    svg.line(p, p + 0.3 * Eigen::Vector2d(std::cos(th), std::sin(th)),
             R"(stroke="#2ca02c" stroke-width="1.5")");
  }
  for (const Eigen::Vector2d& p : trial.trace.shielded) svg.dot(p, 2.5, "#e377c2");
  // Force arrows, scaled so the largest is 0.8 m long.
  double peak = 0.0;
  for (const auto& f : trial.trace.forces) peak = std::max(peak, f.force_n.norm());
  if (peak > 0.0) {
    for (const auto& f : trial.trace.forces) {
      const Eigen::Vector2d tip = f.at + (0.8 / peak) * f.force_n;
      svg.line(f.at, tip, R"(stroke="#9467bd" stroke-width="1.5")");
      svg.dot(tip, 2.0, "#9467bd");
    }
  }
  svg.dot(env.scenario.start.position(), 6.0, "#1f3fb4");
  svg.cross(env.scenario.goal.position(), 8.0, "#d62728");
  const sim::TrialMetrics& m = trial.metrics;
  std::ostringstream caption;
  caption.precision(3);
  caption << (m.reached_goal ? "reached the goal"
              : m.collided   ? "COLLISION"
                             : "timed out")
          << " at t = " << m.time_s << " s; min clearance " << m.min_clearance_m << " m; "
          << m.path_switches << " new path(s)";
  if (m.shielded_steps) caption << "; shield changed " << *m.shielded_steps << " commands";
  svg.text({map.bounds.x_min + 0.1, map.bounds.y_max - 0.3}, caption.str(),
           R"(font-family="sans-serif" font-size="14" fill="black")");
  return svg.str();
}

}  // namespace conav::report
