#include "server/report/tree_json.h"

namespace conav::report {

using nlohmann::json;

json planner_params_json(const planning::PlannerParams& p) {
  const planning::SteeringParams& s = p.steering;
  return json{
      {"k_phi", s.metric.k_phi},
      {"k_delta", s.metric.k_delta},
      {"speed_beta", s.beta},
      {"speed_lambda", s.lambda},
      {"edge_step_m", s.step_m},
      {"edge_tolerance_m", s.tolerance_m},
      {"edge_heading_tolerance_rad", s.heading_tolerance_rad},
      {"max_turn_per_step_rad", s.max_turn_per_step_rad},
      {"max_curvature_1pm", s.max_curvature_1pm},
      {"max_length_factor", s.max_length_factor},
      {"clearance_m", p.clearance_m},
      {"max_extend_m", p.max_extend_m},
      {"rewire_gamma", p.rewire_gamma},
      {"max_rewire_radius", p.max_rewire_radius},
      {"nearest_candidates", p.nearest_candidates},
      {"max_nodes", p.max_nodes},
      {"max_time_s", p.max_time_s},
      {"start_bias", p.start_bias},
      {"seed", p.seed},
  };
}

json pose_json(const geometry::Pose2& pose) { return json::array({pose.x, pose.y, pose.theta}); }

json tree_json(const geometry::Scenario& scenario, const planning::PlannerParams& params,
               const planning::PlannedTree& tree) {
  json obstacles = json::array();
  for (const geometry::Circle& c : scenario.map.obstacles) {
    obstacles.push_back({{"x", c.center.x()}, {"y", c.center.y()}, {"r", c.radius_m}});
  }
  const geometry::Bounds& b = scenario.map.bounds;
  json nodes = json::array();
  const auto& t = tree.tree();
  for (planning::NodeId id = 0; id < t.size(); ++id) {
    const planning::TreeNode& n = t.node(id);
    json edge = json::array();
    for (const geometry::Pose2& p : n.edge) edge.push_back(pose_json(p));
    nodes.push_back({{"id", id},
                     {"pose", pose_json(n.pose)},
                     {"parent", n.parent == planning::kNoNode ? -1 : static_cast<long>(n.parent)},
                     {"cost", n.cost},
                     {"edge", std::move(edge)}});
  }
  json path = json::array();
  for (const geometry::Pose2& p : tree.path()) path.push_back(pose_json(p));
  return json{
      {"scenario", scenario.name},
      {"map", {{"bounds", {b.x_min, b.y_min, b.x_max, b.y_max}}, {"obstacles", obstacles}}},
      {"params", planner_params_json(params)},
      {"start", pose_json(scenario.start)},
      {"goal", pose_json(scenario.goal)},
      {"start_node", tree.has_path() ? static_cast<long>(tree.start_node()) : -1L},
      {"nodes", std::move(nodes)},
      {"path", std::move(path)},
  };
}

}  // namespace conav::report
