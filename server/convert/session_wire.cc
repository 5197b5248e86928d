#include "server/convert/session_wire.h"

#include <cmath>
#include <sstream>

#include "proto/convert/geometry_wire.h"
#include "proto/convert/obstacles_wire.h"
#include "proto/convert/wire_error.h"
#include "proto/convert/wire_limits.h"
#include "server/convert/overrides_wire.h"

namespace conav::convert {

session::SessionRequest from_proto(const v1::CreateSessionRequest& req,
                                   const session::ServerParams& defaults) {
  session::SessionRequest r;
  r.map_id = req.map_id().empty() ? kDefaultMapId : req.map_id();
  r.start = checked_pose(req.start(), "start");
  r.goal = checked_pose(req.goal(), "goal");
  r.planner = defaults.planner;
  r.guidance = defaults.guidance;
  apply_overrides(req.planner(), r.planner);
  apply_overrides(req.guidance(), r.guidance);
  r.record = req.record();
  return r;
}

v1::SessionState to_proto(session::SessionState state) {
  switch (state) {
    case session::SessionState::kPlanning:
      return v1::SESSION_STATE_PLANNING;
    case session::SessionState::kReady:
      return v1::SESSION_STATE_READY;
    case session::SessionState::kFailed:
      return v1::SESSION_STATE_FAILED;
    case session::SessionState::kAtGoal:
      return v1::SESSION_STATE_AT_GOAL;
  }
  return v1::SESSION_STATE_UNSPECIFIED;
}

void fill(const session::SessionInfo& i, v1::SessionInfo* out) {
  out->set_session_id(i.id);
  out->set_map_id(i.map_id);
  out->set_state(to_proto(i.state));
  *out->mutable_start() = to_proto(i.start);
  *out->mutable_goal() = to_proto(i.goal);
  *out->mutable_robot_pose() = to_proto(i.robot_pose);
  out->set_tree_nodes(static_cast<std::uint32_t>(i.tree_nodes));
  if (i.path_id != planning::kNoNode) out->set_path_id(i.path_id);
  out->set_plan_time_s(i.plan_time_s);
  out->set_ready_stamp_s(i.ready_stamp_s);
  out->set_shared_tree(i.shared_tree);
  out->set_failure(i.failure);
  out->set_pilot_connected(i.pilot_connected);
  out->set_robot_connected(i.robot_connected);
  out->set_watchers(static_cast<std::uint32_t>(i.watchers));
}

void fill(const session::Snapshot& s, const std::vector<geometry::Pose2>& path,
          v1::SessionSnapshot* out) {
  fill(s.info, out->mutable_info());
  *out->mutable_force_n() = to_proto(s.force_n);
  *out->mutable_u_ref_mps() = to_proto(s.u_ref_mps);
  *out->mutable_temp_goal_m() = to_proto(s.temp_goal_m);
  *out->mutable_u_clf_mps() = to_proto(s.u_clf_mps);
  *out->mutable_u_cbf_mps() = to_proto(s.u_cbf_mps);
  out->set_speed_mps(s.speed_mps);
  out->set_clearance_m(s.clearance_m);
  out->set_pilot_round_trip_s(s.pilot_round_trip_s);
  out->set_stamp_s(s.stamp_s);
  fill(s.obstacles, out->mutable_obstacles());
  fill(s.sensed, out->mutable_sensed_obstacles());
  for (const session::SessionEvent& e : s.events)
    out->add_events(session::describe(e, s.info.failure));
  for (const geometry::Pose2& p : path) *out->add_path() = to_proto(p);
}

std::chrono::nanoseconds watch_period(const v1::WatchRequest& req) {
  const double rate = req.rate_hz() == 0.0 ? kDefaultWatchRateHz : req.rate_hz();
  if (!std::isfinite(rate) || rate <= 0.0 || rate > kMaxWatchRateHz) {
    std::ostringstream s;
    s << "rate_hz must be in (0, " << kMaxWatchRateHz << "] (0 means " << kDefaultWatchRateHz
      << "), got " << req.rate_hz();
    throw WireError(s.str());
  }
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(1.0 / rate));
}

}  // namespace conav::convert
