#include "server/report/tree_json.h"

#include "server/config/param_fields.h"

namespace conav::report {

using nlohmann::json;

json planner_params_json(const planning::PlannerParams& p) {
  json out = json::object();
  config::visit_planner_params(p, [&](const char* key, const auto& field) { out[key] = field; });
  return out;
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
