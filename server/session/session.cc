#include "server/session/session.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "server/core/geometry/angle.h"
#include "server/core/geometry/distance_field.h"
#include "server/core/guidance/tree_path.h"
#include "server/core/planning/entry_node.h"

namespace conav::session {

Session::Session(std::string id, std::string_view token, std::string_view watch_token,
                 std::string owner, std::string map_id, geometry::Scenario scenario,
                 Settings settings, const Clock& clock)
    : id_(std::move(id)),
      token_hash_(hash_secret(token)),
      watch_hash_(hash_secret(watch_token)),
      owner_(std::move(owner)),
      map_id_(std::move(map_id)),
      scenario_(std::move(scenario)),
      settings_(std::move(settings)),
      clock_(clock),
      tree_start_(scenario_.start),
      robot_pose_(scenario_.start),
      idle_since_(clock.now()) {
  if (scenario_.map.grid) {
    grid_.emplace(scenario_.map.grid, settings_.guidance.grid_range_m,
                  settings_.guidance.grid_max_constraints);
  }
  rebuild_obstacles();
  if (settings_.guidance.shield) shield_.emplace(settings_.guidance, cbf_slots());
  event(SessionEvent::Kind::kPlanning);
}

namespace {

Session::Settings with_record_params(Session::Settings s, const SessionRecord& r) {
  s.planner = r.planner;
  s.guidance = r.guidance;
  s.record = r.record;
  return s;
}

}  // namespace

Session::Session(const SessionRecord& r, Settings settings, const Clock& clock, double idle_s)
    : id_(r.id),
      token_hash_(hash_from_hex(r.token_hash)),
      watch_hash_(hash_from_hex(r.watch_hash)),
      owner_(r.owner),
      map_id_(r.map_id),
      scenario_{r.map_id, r.map, r.start, r.goal},
      settings_(with_record_params(std::move(settings), r)),
      clock_(clock),
      // It plans again (its tree is regrown) and then takes up the state it had.
      state_(r.state == SessionState::kFailed ? SessionState::kFailed : SessionState::kPlanning),
      tree_start_(r.tree_start),
      restored_state_(r.state),
      restored_path_(r.path_id),
      // A failed session never had guidance to wait for: its pilot drives as before.
      held_(r.state != SessionState::kFailed),
      failure_(r.failure),
      dynamic_(r.obstacles),
      robot_pose_(r.robot_pose),
      idle_since_(clock.now() - std::chrono::duration_cast<std::chrono::nanoseconds>(
                                    std::chrono::duration<double>(idle_s))),
      restored_from_unix_s_(r.written_unix_s) {
  if (scenario_.map.grid) {
    grid_.emplace(scenario_.map.grid, settings_.guidance.grid_range_m,
                  settings_.guidance.grid_max_constraints);
  }
  rebuild_obstacles();
  if (settings_.guidance.shield) shield_.emplace(settings_.guidance, cbf_slots());
  event(SessionEvent::Kind::kPlanning);
}

bool Session::has_tree() const {
  const std::lock_guard lock(mutex_);
  return outcome_ != nullptr;
}

geometry::Pose2 Session::tree_start() const {
  const std::lock_guard lock(mutex_);
  return tree_start_;
}

SessionRecord Session::record(double now_unix_s) const {
  const TimePoint now = clock_.now();
  const std::lock_guard lock(mutex_);
  SessionRecord r;
  r.id = id_;
  r.token_hash = to_hex(token_hash_);
  r.watch_hash = to_hex(watch_hash_);
  r.owner = owner_;
  r.map_id = map_id_;
  r.map = scenario_.map;
  r.start = scenario_.start;
  r.goal = scenario_.goal;
  r.tree_start = tree_start_;
  r.planner = settings_.planner;
  r.guidance = settings_.guidance;
  r.state = held_ ? restored_state_ : state_;  // Regrowing is not a state to keep.
  r.failure = failure_;
  r.record = settings_.record;
  if (guidance_ && guidance_->tracker()) {
    r.path_id = guidance_->tracker()->path().first_node();
  } else {
    r.path_id = restored_path_;  // Still waiting for the tree: the path it will take again.
  }
  r.robot_pose = robot_pose_;
  r.obstacles = dynamic_;
  if (!pilot_attached_ && !robot_attached_ && watchers_ == 0) {
    r.idle_since_unix_s = now_unix_s - std::chrono::duration<double>(now - idle_since_).count();
  }
  r.written_unix_s = now_unix_s;
  if (outcome_ && outcome_->tree) r.tree_nodes = outcome_->tree->tree().size();
  return r;
}

Session::Access Session::access(std::string_view token) const {
  if (token.empty()) return Access::kNone;
  const SecretHash h = hash_secret(token);
  const bool drive = same_hash(h, token_hash_);
  const bool watch = same_hash(h, watch_hash_);
  return drive ? Access::kDrive : watch ? Access::kWatch : Access::kNone;
}

void Session::on_tree(const std::shared_ptr<const TreeOutcome>& outcome, bool shared) {
  // Everything that allocates happens here, before the lock, not in the guidance loop.
  std::optional<guidance::Guidance> g;
  std::string failure = outcome->failure;
  planning::NodeId restored_path = planning::kNoNode;
  {
    const std::lock_guard lock(mutex_);
    restored_path = restored_path_;
  }
  if (outcome->solved) {
    planning::NodeId entry = outcome->tree->start_node();
    if (restored_path != planning::kNoNode && restored_path < outcome->tree->tree().size()) {
      entry = restored_path;  // The path it was on: the tree is the same, regrown.
    } else if (!(outcome->tree->tree().node(entry).pose == scenario_.start)) {
      entry = planning::find_entry_node(*outcome->tree, scenario_.map, scenario_.start,
                                        settings_.planner);
    }
    if (entry == planning::kNoNode) {
      failure = "the start cannot reach the shared tree for this goal; move the start or " +
                std::string("plan a tree of its own with another planner seed");
    } else {
      g.emplace(settings_.guidance, outcome->tree, scenario_.goal, scenario_.map.obstacles.size(),
                entry);
    }
  }
  const std::lock_guard lock(mutex_);
  outcome_ = outcome;
  shared_tree_ = shared;
  if (outcome->solved) tree_start_ = outcome->tree->tree().node(outcome->tree->start_node()).pose;
  changed();
  if (g) {
    guidance_ = std::move(g);
    guidance_->reserve_obstacles(cbf_slots());  // Dynamic ones may be here already.
    // A session restored at its goal is there again; any other is ready.
    state_ = held_ && restored_state_ == SessionState::kAtGoal ? SessionState::kAtGoal
                                                               : SessionState::kReady;
    held_ = false;
    ready_at_ = clock_.now();
    event(SessionEvent::Kind::kReady);
  } else {
    failure_ = failure;
    state_ = SessionState::kFailed;
    event(SessionEvent::Kind::kFailed);
  }
}

SessionInfo Session::info() const {
  const std::lock_guard lock(mutex_);
  SessionInfo i;
  i.id = id_;
  i.map_id = map_id_;
  i.state = state_;
  i.start = scenario_.start;
  i.goal = scenario_.goal;
  i.robot_pose = robot_pose_;
  if (outcome_ && outcome_->tree) i.tree_nodes = outcome_->tree->tree().size();
  if (outcome_) i.plan_time_s = outcome_->plan_time_s;
  if (ready_at_)
    i.ready_stamp_s = std::chrono::duration<double>(ready_at_->time_since_epoch()).count();
  if (guidance_ && guidance_->tracker()) i.path_id = guidance_->tracker()->path().first_node();
  i.shared_tree = shared_tree_;
  i.failure = failure_;
  i.pilot_connected = pilot_attached_;
  i.robot_connected = robot_attached_;
  i.watchers = watchers_;
  return i;
}

namespace {

double seconds(TimePoint t) { return std::chrono::duration<double>(t.time_since_epoch()).count(); }

}  // namespace

PilotResult Session::guide(const PilotInput& in) {
  const TimePoint now = clock_.now();
  const std::lock_guard lock(mutex_);
  PilotResult r;
  rejecting_ = false;
  expire_sensed(now);
  r.server_stamp_s = seconds(now);
  r.setpoint.no_force = true;
  if (in.stamp_s > 0.0) {
    const double delay = r.server_stamp_s - in.stamp_s;
    pilot_delay_.add(r.server_stamp_s, delay, delay);
    r.lag_s = delay - *pilot_delay_.best();
    r.late = r.lag_s > settings_.pilot_timeout_s;
  }
  if (!r.late) {
    last_pilot_ = now;
    last_command_ = in;
  }
  if (last_robot_) r.robot_state_age_s = std::chrono::duration<double>(now - *last_robot_).count();
  // The set-point for where the robot will be when the pilot's answer to it lands: the
  // station's round trip and the robot state's age ahead of the last state (a Smith
  // predictor's idea: the link's delay is taken out of the loop the pilot closes).
  geometry::Pose2 pose = robot_pose_;
  if (in.predict_s > 0.0 && last_robot_) {
    r.predicted_s = std::min(settings_.max_prediction_s, in.predict_s + r.robot_state_age_s);
    pose =
        guidance::predict_pose(robot_pose_, robot_speed_mps_, robot_yaw_rate_radps_, r.predicted_s);
  }
  command_model_.heading_rad = pose.theta;
  const Eigen::Vector2d u_ref =
      in.planar ? in.velocity_mps
                : guidance::command_velocity(command_model_, in.speed_mps, in.yaw_rate_radps);
  last_u_ref_ = u_ref;
  if (!guidance_) {
    r.planning = true;
    return r;
  }
  std::optional<geometry::Pose2> measured;  // Line 2 is the robot's, not the prediction's.
  if (r.predicted_s > 0.0) measured = robot_pose_;
  add_grid_obstacles(pose.position());
  r.out =
      guidance_->step({pose.position(), pose.theta, u_ref, robot_speed_mps_, robot_yaw_rate_radps_},
                      cbf_obstacles_, measured);
  const ForceBound bound = bound_force(r.out, settings_.guidance.max_force_n);
  r.force_limited = bound.limited;
  r.output_invalid = bound.invalid;
  if (last_robot_ && r.robot_state_age_s > settings_.robot_timeout_s) {
    r.robot_lost = true;
    r.out.force_n.setZero();
    r.out.raw_force_n.setZero();
    r.out.haptic = {};
  }
  r.setpoint = r.out.setpoint;  // The step's, not derived again.
  r.setpoint.no_force = r.robot_lost || r.output_invalid || r.out.at_goal || r.out.invalid_input;
  last_output_ = r.out;
  if (r.out.qp_infeasible && !qp_infeasible_) event(SessionEvent::Kind::kQpInfeasible);
  qp_infeasible_ = r.out.qp_infeasible;
  if (r.out.new_path) {
    event(SessionEvent::Kind::kNewPath, r.out.path_id);
    changed();
  }
  if (r.out.at_goal && state_ != SessionState::kAtGoal) {
    changed();
    state_ = SessionState::kAtGoal;
    event(SessionEvent::Kind::kAtGoal);
  }
  return r;
}

void Session::set_lease(std::shared_ptr<const LeaseDeadline> lease) {
  const std::lock_guard lock(mutex_);
  lease_ = std::move(lease);
}

bool Session::lease_holds(TimePoint now) const {
  const std::lock_guard lock(mutex_);
  return !lease_ || lease_->holds_at(now);
}

DriveResult Session::drive(const RobotInput& in) {
  const TimePoint now = clock_.now();
  const std::lock_guard lock(mutex_);
  expire_sensed(now);
  if (relocalizations_ && *relocalizations_ != in.relocalizations) {
    // The localizer moved the robot on purpose: take the path up from where it is now, not
    // from the progress made at the old pose.
    if (guidance_) guidance_->relocalized();
    event(SessionEvent::Kind::kRelocalized);
  }
  relocalizations_ = in.relocalizations;
  robot_pose_ = in.pose;
  robot_speed_mps_ = in.speed_mps;
  robot_yaw_rate_radps_ = in.yaw_rate_radps;
  last_robot_ = now;
  changed();
  DriveResult d;
  if (held_ || (lease_ && !lease_->holds_at(now))) {
    d.held = true;
    return d;  // Zero twist until the restored session's guidance is live, or the lease is.
  }
  const double silence =
      last_pilot_ ? std::chrono::duration<double>(now - *last_pilot_).count() : 1e300;
  if (silence > settings_.pilot_timeout_s) {
    // Once per silence, and only after a pilot had driven (not while none has come yet).
    if (!pilot_stale_ && last_pilot_) event(SessionEvent::Kind::kPilotStale);
    pilot_stale_ = true;
    return d;  // Zero twist, stale.
  }
  // A new pilot stream learns its delay's baseline (the best arrival - stamp) from its own
  // commands: a backlog handed over at once (a stream whose opening waited on the store, the
  // commands queued meanwhile) would each look fresh against the best so far. So its commands
  // drive only once the stream has run pilot_timeout_s, the backlog read and the baseline true.
  // Unstamped commands (a lockstep simulation's) have no delay to judge: none is held back.
  // Not a silence: no event.
  if (pilot_attached_at_ && last_command_.stamp_s > 0.0 &&
      std::chrono::duration<double>(now - *pilot_attached_at_).count() <
          settings_.pilot_timeout_s) {
    return d;  // Zero twist, stale.
  }
  pilot_stale_ = false;
  d.pilot_stale = false;
  const PilotInput& c = last_command_;
  d.pilot_seq = c.seq;
  d.pilot_stamp_s = c.stamp_s;
  if (c.planar) {
    d.velocity_mps = c.velocity_mps;
    d.speed_mps = c.velocity_mps.dot(in.pose.heading());
    if (c.velocity_mps.norm() > 1e-6) {
      const double bearing = std::atan2(c.velocity_mps.y(), c.velocity_mps.x());
      d.yaw_rate_radps = settings_.heading_gain_1ps * geometry::wrap_angle(bearing - in.pose.theta);
    }
  } else {
    d.speed_mps = c.speed_mps;
    d.yaw_rate_radps = c.yaw_rate_radps;
    d.velocity_mps = c.speed_mps * in.pose.heading();
  }
  if (shield_) {
    // The same CBF, at the pose just received: what the robot will act on.
    add_grid_obstacles(in.pose.position());
    const guidance::ShieldResult s = shield_->filter(
        in.pose, d.speed_mps, d.yaw_rate_radps, cbf_obstacles_, {in.speed_mps, in.yaw_rate_radps});
    d.shielded = s.shielded;
    if (s.shielded) {
      d.speed_mps = s.twist.speed_mps;
      d.yaw_rate_radps = s.twist.yaw_rate_radps;
      d.velocity_mps = d.speed_mps * in.pose.heading();
    }
  }
  return d;
}

void Session::rebuild_obstacles() {
  cbf_obstacles_.clear();
  for (const geometry::Circle& c : scenario_.map.obstacles) {
    cbf_obstacles_.push_back({c.center, c.radius_m, Eigen::Vector2d::Zero()});
  }
  for (const auto& [id, o] : dynamic_) cbf_obstacles_.push_back(o);
  for (const auto& [id, o] : sensed_) cbf_obstacles_.push_back(o);
  grid_first_ = cbf_obstacles_.size();
  cbf_obstacles_.reserve(cbf_slots());
}

void Session::add_grid_obstacles(const Eigen::Vector2d& at) {
  if (grid_) grid_->update(at, cbf_obstacles_, grid_first_);
}

void Session::expire_sensed(TimePoint now) {
  if (sensed_.empty()) return;
  if (std::chrono::duration<double>(now - sensed_at_).count() <= settings_.sensed_obstacle_ttl_s) {
    return;
  }
  sensed_.clear();
  rebuild_obstacles();       // Smaller: no allocation.
  reroute_around_unknown();  // Lifts the veto on the paths they blocked.
}

std::size_t Session::set_sensed_obstacles(
    std::vector<std::pair<std::uint32_t, guidance::MovingCircle>> obs) {
  // The map's own obstacles, seen by the laser, are already known: keep only the others.
  // On a grid map the laser also sees the walls; those scan_circles does not drop as straight
  // (a door jamb's corner, a desk's) fit circles centred in or at the wall.
  const auto is_map = [&](const guidance::MovingCircle& o) {
    for (const geometry::Circle& m : scenario_.map.obstacles) {
      if ((o.center - m.center).norm() <= m.radius_m + kMapMatchM) return true;
    }
    return scenario_.map.grid && scenario_.map.grid->clearance_m(o.center) <= kMapMatchM;
  };
  const std::size_t before = obs.size();
  std::erase_if(obs, [&](const auto& entry) { return is_map(entry.second); });
  const TimePoint now = clock_.now();
  const std::lock_guard lock(mutex_);
  sensed_ = std::move(obs);
  sensed_at_ = now;
  rebuild_obstacles();
  if (guidance_) guidance_->reserve_obstacles(cbf_slots());
  if (shield_) shield_->reserve_obstacles(cbf_slots());
  reroute_around_unknown();
  return before - sensed_.size();
}

void Session::reroute_around_unknown() {
  if (!guidance_ || state_ != SessionState::kReady) return;
  // cbf_obstacles_ holds the map's first (and its grid's last); the planned paths keep clear
  // of those already.
  const std::span<const guidance::MovingCircle> unknown =
      std::span<const guidance::MovingCircle>(cbf_obstacles_)
          .subspan(scenario_.map.obstacles.size(), grid_first_ - scenario_.map.obstacles.size());
  const planning::NodeId path = guidance_->reroute(robot_pose_, unknown);
  if (path != planning::kNoNode) {
    event(SessionEvent::Kind::kNewPath, path);
    changed();
  }
}

void Session::set_obstacles(std::vector<std::pair<std::uint32_t, guidance::MovingCircle>> obs) {
  const std::lock_guard lock(mutex_);
  dynamic_ = std::move(obs);
  changed();
  rebuild_obstacles();
  if (guidance_) guidance_->reserve_obstacles(cbf_slots());
  if (shield_) shield_->reserve_obstacles(cbf_slots());
  reroute_around_unknown();
}

void Session::event(SessionEvent::Kind kind, planning::NodeId path) {
  events_.push({kind, path, seconds(clock_.now())});
}

void Session::note_rejected() {
  const std::lock_guard lock(mutex_);
  if (!rejecting_) event(SessionEvent::Kind::kRejected);
  rejecting_ = true;
}

Snapshot Session::snapshot(std::uint64_t* event_cursor) {
  Snapshot s;
  s.info = info();
  const TimePoint now = clock_.now();
  const std::lock_guard lock(mutex_);
  s.stamp_s = seconds(now);
  s.force_n = last_output_.force_n;
  s.u_ref_mps = last_u_ref_;
  s.u_clf_mps = last_output_.u_clf_mps;
  s.u_cbf_mps = last_output_.u_cbf_mps;
  s.temp_goal_m = last_output_.temp_goal_m;
  s.speed_mps = robot_speed_mps_;
  s.pilot_round_trip_s = last_command_.predict_s;
  s.obstacles = dynamic_;
  expire_sensed(now);
  s.sensed = sensed_;
  double clearance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < grid_first_; ++i) {
    const guidance::MovingCircle& o = cbf_obstacles_[i];
    clearance = std::min(clearance, (robot_pose_.position() - o.center).norm() - o.radius_m);
  }
  if (scenario_.map.grid) {
    clearance = std::min(clearance, scenario_.map.grid->clearance_m(robot_pose_.position()));
  }
  s.clearance_m = std::isfinite(clearance) ? clearance : 0.0;
  if (event_cursor) s.events = events_.since(event_cursor);
  return s;
}

std::shared_ptr<const planning::PlannedTree> Session::tree() const {
  const std::lock_guard lock(mutex_);
  return outcome_ && outcome_->solved ? outcome_->tree : nullptr;
}

std::vector<geometry::Pose2> Session::current_path() const {
  const std::lock_guard lock(mutex_);
  if (!guidance_ || !guidance_->tracker()) return {};
  return guidance_->tracker()->path().poses();
}

bool Session::attach_pilot() {
  const std::lock_guard lock(mutex_);
  if (pilot_attached_ || closed_) return false;
  pilot_attached_ = true;
  changed();
  pilot_delay_.reset();  // Another station may have another clock.
  pilot_attached_at_ = clock_.now();
  return true;
}
void Session::detach_pilot() {
  const std::lock_guard lock(mutex_);
  pilot_attached_ = false;
  note_detached();
}
bool Session::attach_robot() {
  const std::lock_guard lock(mutex_);
  if (robot_attached_ || closed_) return false;
  robot_attached_ = true;
  changed();
  return true;
}
void Session::detach_robot() {
  const std::lock_guard lock(mutex_);
  robot_attached_ = false;
  relocalizations_.reset();  // A new robot stream counts its own.
  note_detached();
}
bool Session::add_watcher(std::size_t limit) {
  const std::lock_guard lock(mutex_);
  if (watchers_ >= limit) return false;
  ++watchers_;
  changed();
  return true;
}
void Session::remove_watcher() {
  const std::lock_guard lock(mutex_);
  if (watchers_ > 0) --watchers_;
  note_detached();
}

void Session::note_detached() {
  changed();
  if (!pilot_attached_ && !robot_attached_ && watchers_ == 0) idle_since_ = clock_.now();
}

std::optional<TimePoint> Session::idle_since() const {
  const std::lock_guard lock(mutex_);
  if (pilot_attached_ || robot_attached_ || watchers_ > 0) return std::nullopt;
  return idle_since_;
}
void Session::close() {
  const std::lock_guard lock(mutex_);
  closed_ = true;
}
bool Session::closed() const {
  const std::lock_guard lock(mutex_);
  return closed_;
}
void Session::hand_over() {
  const std::lock_guard lock(mutex_);
  closed_ = true;
  handed_over_ = true;
}
bool Session::handed_over() const {
  const std::lock_guard lock(mutex_);
  return handed_over_;
}

}  // namespace conav::session
