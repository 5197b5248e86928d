#include "server/http/live_feed.h"

#include <cmath>

namespace conav::http {

using nlohmann::json;

namespace {

json pose_json(const geometry::Pose2& p) { return {{"x", p.x}, {"y", p.y}, {"theta", p.theta}}; }

/// Non-finite numbers have no JSON form: 0 stands in (a page must never fail to parse).
double finite(double v) { return std::isfinite(v) ? v : 0.0; }

}  // namespace

json session_json(const session::SessionInfo& i) {
  return {{"session_id", i.id},
          {"map_id", i.map_id},
          {"state", session::to_string(i.state)},
          {"start", pose_json(i.start)},
          {"goal", pose_json(i.goal)},
          {"robot_pose", pose_json(i.robot_pose)},
          {"tree_nodes", i.tree_nodes},
          {"plan_time_s", i.plan_time_s},
          {"path_id", i.path_id == planning::kNoNode ? json(nullptr) : json(i.path_id)},
          {"pilot_connected", i.pilot_connected},
          {"robot_connected", i.robot_connected},
          {"watchers", i.watchers},
          {"failure", i.failure}};
}

json session_list(const session::SessionManager& manager, const session::Caller& caller) {
  json rows = json::array();
  for (const session::SessionInfo& i : manager.list_info(caller)) rows.push_back(session_json(i));
  return {{"replica", manager.replica_name()}, {"sessions", std::move(rows)}};
}

report::Scene session_scene(const session::Session& s) {
  report::Scene scene;
  scene.map = s.scenario().map;
  scene.d_safe_m2 = s.settings().guidance.cbf.d_safe_m2;
  scene.start = s.scenario().start.position();
  scene.goal = s.scenario().goal.position();
  if (const auto tree = s.tree()) {
    scene.tree_edges.reserve(tree->tree().size());
    for (const planning::TreeNode& n : tree->tree().nodes()) {
      if (!n.edge.empty()) scene.tree_edges.push_back(n.edge);
    }
  }
  scene.path = s.current_path();
  return scene;
}

LiveFeed::LiveFeed(std::shared_ptr<session::Session> session) : session_(std::move(session)) {}

json LiveFeed::scene() {
  had_tree_ = session_->tree() != nullptr;
  report::Scene scene = session_scene(*session_);
  scene.track = {session_->info().robot_pose};  // Frames' trail_add points go on from here.
  has_trail_point_ = true;
  last_trail_ = scene.track.front();
  // The drawing has the path as it is now; frames send it again only when it changes.
  sent_path_ = session_->info().path_id;
  path_sent_ = true;
  return {{"type", "scene"},
          {"session", session_json(session_->info())},
          {"drawing", report::scene_drawing(scene)}};
}

json LiveFeed::next() {
  if (!had_tree_ && session_->tree() != nullptr) return scene();
  const session::Snapshot s = session_->snapshot(&event_cursor_);
  report::LiveView v;
  v.robot = s.info.robot_pose;
  if (s.info.state == session::SessionState::kReady) v.temp_goal = s.temp_goal_m;
  v.u_ref_mps = s.u_ref_mps;
  v.u_clf_mps = s.u_clf_mps;
  v.u_cbf_mps = s.u_cbf_mps;
  v.force_n = s.force_n;
  for (const auto& [id, o] : s.obstacles) v.dynamic.push_back({o.center, o.radius_m});
  for (const auto& [id, o] : s.sensed) v.sensed.push_back({o.center, o.radius_m});
  json frame = {{"type", "frame"},
                {"t", s.stamp_s},
                {"session", session_json(s.info)},
                {"live", report::live_layer(v)},
                {"plot",
                 {{"force_n", finite(s.force_n.norm())},
                  {"speed_mps", finite(std::abs(s.speed_mps))},
                  {"clearance_m", finite(s.clearance_m)},
                  {"round_trip_ms", finite(1e3 * s.pilot_round_trip_s)}}}};
  json trail = json::array();
  const geometry::Pose2& p = s.info.robot_pose;
  if (!has_trail_point_ || std::hypot(p.x - last_trail_.x, p.y - last_trail_.y) >= kTrailStepM) {
    trail.push_back(json::array({p.x, p.y}));
    last_trail_ = p;
    has_trail_point_ = true;
  }
  frame["trail_add"] = std::move(trail);
  if (!path_sent_ || s.info.path_id != sent_path_) {
    frame["path"] = report::path_layer(session_->current_path());
    sent_path_ = s.info.path_id;
    path_sent_ = true;
  }
  json events = json::array();
  for (const session::SessionEvent& e : s.events) {
    events.push_back({{"kind", session::kind_name(e.kind)},
                      {"text", session::describe(e, s.info.failure)},
                      {"t", e.stamp_s}});
  }
  frame["events"] = std::move(events);
  return frame;
}

}  // namespace conav::http
