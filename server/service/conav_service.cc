#include "server/service/conav_service.h"

#include <chrono>
#include <cmath>
#include <optional>
#include <variant>

#include <grpcpp/alarm.h>

#include "server/service/translate.h"

namespace conav::service {

using grpc::Status;
using grpc::StatusCode;
using session::ErrorCode;
using session::ServiceError;

namespace {

std::string metadata(const grpc::CallbackServerContext* ctx, const char* key) {
  const auto& md = ctx->client_metadata();
  const auto it = md.find(key);
  return it == md.end() ? std::string() : std::string(it->second.data(), it->second.size());
}

std::shared_ptr<session::Session> authorize(CoNavService& svc,
                                            const grpc::CallbackServerContext* ctx) {
  return svc.manager().authorize(metadata(ctx, "x-conav-session"), metadata(ctx, "x-conav-token"));
}

/// Runs `body` and finishes the unary call with its status, mapping API errors.
template <class Body>
grpc::ServerUnaryReactor* unary(CoNavService& svc, grpc::CallbackServerContext* ctx, Body body) {
  grpc::ServerUnaryReactor* reactor = ctx->DefaultReactor();
  try {
    body();
    reactor->Finish(Status::OK);
  } catch (const ServiceError& e) {
    reactor->Finish(svc.failed(to_status(e)));
  } catch (const std::exception& e) {
    reactor->Finish(svc.failed(Status(StatusCode::INTERNAL, e.what())));
  }
  return reactor;
}

/// The shared part of the three stream reactors: finishing once, from any thread, and never
/// while a write is in flight. Decisions are taken under the mutex and acted on outside it:
/// gRPC may run OnDone (which deletes the reactor) as soon as Finish is called, so nothing of
/// the reactor, its mutex included, may be touched after Finish, and no gRPC call is made
/// with the mutex held.
class StreamState {
 public:
  /// True when the caller must now call Finish (exactly once across all callers).
  bool claim_finish() {
    const std::lock_guard lock(mutex_);
    if (finished_) return false;
    finished_ = true;
    return true;
  }
  /// Before a write: false when the stream is finished (do not write).
  bool begin_write() {
    const std::lock_guard lock(mutex_);
    if (finished_) return false;
    writing_ = true;
    return true;
  }
  /// After a write: the status to finish with now if a stop came during it.
  std::optional<Status> end_write() {
    const std::lock_guard lock(mutex_);
    writing_ = false;
    if (!stop_pending_ || finished_) return std::nullopt;
    finished_ = true;
    return pending_;
  }
  /// From another thread: the status to finish with now, or nothing (a write is in flight
  /// and end_write() will return it, or it is finished already).
  std::optional<Status> request_stop(const Status& status) {
    const std::lock_guard lock(mutex_);
    if (finished_ || stop_pending_) return std::nullopt;
    if (writing_) {
      stop_pending_ = true;
      pending_ = status;
      return std::nullopt;
    }
    finished_ = true;
    return status;
  }
  /// Records a stop for the owner to act on at its next step (never finishes here).
  bool request_stop_later(const Status& status) {
    const std::lock_guard lock(mutex_);
    if (finished_ || stop_pending_) return false;
    stop_pending_ = true;
    pending_ = status;
    return true;
  }
  bool stop_requested() {
    const std::lock_guard lock(mutex_);
    return stop_pending_;
  }
  Status pending() {
    const std::lock_guard lock(mutex_);
    return pending_;
  }

 private:
  std::mutex mutex_;
  bool writing_ = false;
  bool finished_ = false;
  bool stop_pending_ = false;
  Status pending_;
};

/// What opening a session's stream gives: the session, or the status to finish with.
using Opened = std::variant<std::shared_ptr<session::Session>, Status>;

/// The checks every session stream makes before its first read: the token, shutdown, and one
/// stream of each kind per session (`attach` claims it).
Opened open_stream(CoNavService& svc, const grpc::CallbackServerContext* ctx,
                   bool (session::Session::*attach)(), const char* kind) {
  std::shared_ptr<session::Session> s;
  try {
    s = authorize(svc, ctx);
  } catch (const ServiceError& e) {
    return svc.failed(to_status(e));
  }
  if (svc.shutting_down()) return Status(StatusCode::UNAVAILABLE, "the server is shutting down");
  if (!((*s).*attach)()) {
    return svc.failed(Status(StatusCode::FAILED_PRECONDITION,
                             "session '" + s->id() + "' has a " + kind +
                                 " stream already (or is closed); one at a time"));
  }
  return s;
}

// ---------------------------------------------------------------------------------------
class PilotReactor final : public grpc::ServerBidiReactor<v1::PilotCommand, v1::GuidanceReply>,
                           public StoppableStream {
 public:
  PilotReactor(CoNavService& svc, grpc::CallbackServerContext* ctx) : svc_(svc) {
    Opened opened = open_stream(svc_, ctx, &session::Session::attach_pilot, "pilot");
    if (const Status* refused = std::get_if<Status>(&opened)) {
      finish(*refused);
      return;
    }
    session_ = std::get<std::shared_ptr<session::Session>>(std::move(opened));
    attached_ = true;
    svc_.add_stream(this);
    registered_ = true;
    StartRead(&command_);
  }

  void OnReadDone(bool ok) override {
    if (!ok) {
      finish(Status::OK);  // The station closed its side.
      return;
    }
    if (session_->closed()) {
      finish(Status(StatusCode::CANCELLED, "session '" + session_->id() + "' was closed"));
      return;
    }
    const auto t0 = std::chrono::steady_clock::now();
    reply_.Clear();
    reply_.set_seq(command_.seq());
    const std::string problem = pilot_command_problem(command_);
    if (!problem.empty()) {
      reply_.set_rejected(true);
      reply_.set_reject_reason(problem);
    } else {
      const session::PilotResult r = session_->guide(to_input(command_));
      reply_.set_planning(r.planning);
      if (!r.planning) {
        const guidance::GuidanceOutput& o = r.out;
        *reply_.mutable_force_n() = to_proto(o.force_n);
        reply_.set_force_linear_n(o.haptic.linear_n);
        reply_.set_force_angular_n(o.haptic.angular_n);
        *reply_.mutable_u_clf_mps() = to_proto(o.u_clf_mps);
        *reply_.mutable_u_cbf_mps() = to_proto(o.u_cbf_mps);
        *reply_.mutable_temp_goal_m() = to_proto(o.temp_goal_m);
        reply_.set_path_id(o.path_id);
        reply_.set_new_path(o.new_path);
        reply_.set_at_goal(o.at_goal);
        reply_.set_qp_infeasible(o.qp_infeasible);
        reply_.set_zero_command(o.zero_command);
        if (o.invalid_input) {
          reply_.set_rejected(true);
          reply_.set_reject_reason("the guidance refused a non-finite state");
        }
      }
    }
    const double us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    reply_.set_compute_time_us(us);
    if (svc_.hooks().on_pilot_command) svc_.hooks().on_pilot_command(us);
    if (state_.begin_write()) StartWrite(&reply_);
  }

  void OnWriteDone(bool ok) override {
    if (const std::optional<Status> stop = state_.end_write()) {
      Finish(*stop);
      return;
    }
    if (!ok) {
      finish(Status(StatusCode::CANCELLED, "the station went away"));
      return;
    }
    StartRead(&command_);
  }

  void stop(const Status& status) override {
    if (const std::optional<Status> now = state_.request_stop(status)) Finish(*now);
  }

  void OnDone() override {
    if (attached_) session_->detach_pilot();
    if (registered_) svc_.remove_stream(this);
    delete this;
  }

 private:
  void finish(const Status& status) {
    if (state_.claim_finish()) Finish(status);
  }

  CoNavService& svc_;
  std::shared_ptr<session::Session> session_;
  bool attached_ = false;
  bool registered_ = false;
  StreamState state_;
  v1::PilotCommand command_;
  v1::GuidanceReply reply_;
};

// ---------------------------------------------------------------------------------------
class RobotReactor final : public grpc::ServerBidiReactor<v1::RobotState, v1::DriveCommand>,
                           public StoppableStream {
 public:
  RobotReactor(CoNavService& svc, grpc::CallbackServerContext* ctx) : svc_(svc) {
    Opened opened = open_stream(svc_, ctx, &session::Session::attach_robot, "robot");
    if (const Status* refused = std::get_if<Status>(&opened)) {
      finish(*refused);
      return;
    }
    session_ = std::get<std::shared_ptr<session::Session>>(std::move(opened));
    attached_ = true;
    svc_.add_stream(this);
    registered_ = true;
    StartRead(&state_in_);
  }

  void OnReadDone(bool ok) override {
    if (!ok) {
      finish(Status::OK);
      return;
    }
    if (session_->closed()) {
      const Status closed(StatusCode::CANCELLED, "session '" + session_->id() + "' was closed");
      if (state_.claim_finish()) finish_with_zero_twist(closed);
      return;
    }
    command_.Clear();
    command_.set_seq(state_in_.seq());
    const std::string problem = robot_state_problem(state_in_);
    if (!problem.empty()) {
      command_.set_rejected(true);
      command_.set_reject_reason(problem);
      command_.set_pilot_stale(true);
    } else {
      const session::DriveResult d = session_->drive(
          {from_proto(state_in_.pose()), state_in_.speed_mps(), state_in_.yaw_rate_radps()});
      command_.set_speed_mps(d.speed_mps);
      command_.set_yaw_rate_radps(d.yaw_rate_radps);
      *command_.mutable_velocity_mps() = to_proto(d.velocity_mps);
      command_.set_pilot_stale(d.pilot_stale);
    }
    if (state_.begin_write()) StartWrite(&command_);
  }

  void OnWriteDone(bool ok) override {
    if (const std::optional<Status> stop = state_.end_write()) {
      finish_with_zero_twist(*stop);
      return;
    }
    if (!ok) {
      finish(Status(StatusCode::CANCELLED, "the robot went away"));
      return;
    }
    StartRead(&state_in_);
  }

  /// A zero twist first, so the base stops even if it ignores the stream's end.
  void stop(const Status& status) override {
    if (const std::optional<Status> now = state_.request_stop(status)) finish_with_zero_twist(*now);
  }

  void OnDone() override {
    if (attached_) session_->detach_robot();
    if (registered_) svc_.remove_stream(this);
    delete this;
  }

 private:
  /// After claiming the finish (the caller holds the right to it).
  void finish_with_zero_twist(const Status& status) {
    stop_command_.Clear();
    stop_command_.set_pilot_stale(true);
    StartWriteAndFinish(&stop_command_, grpc::WriteOptions(), status);
  }
  void finish(const Status& status) {
    if (state_.claim_finish()) Finish(status);
  }

  CoNavService& svc_;
  std::shared_ptr<session::Session> session_;
  bool attached_ = false;
  bool registered_ = false;
  StreamState state_;
  v1::RobotState state_in_;
  v1::DriveCommand command_;
  v1::DriveCommand stop_command_;
};

// ---------------------------------------------------------------------------------------
/// Snapshots on an alarm. At any time exactly one of {alarm pending, write pending,
/// finished} holds, so OnDone (and delete) never comes while the alarm can still fire.
class WatchReactor final : public grpc::ServerWriteReactor<v1::SessionSnapshot>,
                           public StoppableStream {
 public:
  WatchReactor(CoNavService& svc, const v1::WatchRequest* req) : svc_(svc) {
    try {
      session_ = svc_.manager().find(req->session_id());
    } catch (const ServiceError& e) {
      finish(svc_.failed(to_status(e)));
      return;
    }
    const double rate = req->rate_hz() == 0.0 ? 10.0 : req->rate_hz();
    if (!std::isfinite(rate) || rate <= 0.0 || rate > 50.0) {
      const Status bad(
          StatusCode::INVALID_ARGUMENT,
          "rate_hz must be in (0, 50] (0 means 10), got " + std::to_string(req->rate_hz()));
      session_.reset();
      finish(svc_.failed(bad));
      return;
    }
    period_ = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(1.0 / rate));
    session_->add_watcher();
    svc_.add_stream(this);
    registered_ = true;
    write_snapshot();  // The first at once.
  }

  void OnWriteDone(bool ok) override {
    if (const std::optional<Status> stop = state_.end_write()) {
      Finish(*stop);
      return;
    }
    if (!ok || cancelled_) {
      finish(Status::OK);
      return;
    }
    alarm_.Set(std::chrono::system_clock::now() + period_, [this](bool) { on_alarm(); });
  }

  void OnCancel() override { cancelled_ = true; }

  /// Takes effect at the next alarm or write completion: the stream never finishes while the
  /// alarm is set, so OnDone cannot come before the alarm's callback has run.
  void stop(const Status& status) override { (void)state_.request_stop_later(status); }

  void OnDone() override {
    if (registered_) {
      session_->remove_watcher();
      svc_.remove_stream(this);
    }
    delete this;
  }

 private:
  void on_alarm() {
    if (state_.stop_requested()) {
      finish(state_.pending());
      return;
    }
    if (cancelled_) {
      finish(Status::OK);
      return;
    }
    if (session_->closed()) {
      finish(Status(StatusCode::CANCELLED, "session '" + session_->id() + "' was closed"));
      return;
    }
    write_snapshot();
  }

  void finish(const Status& status) {
    if (state_.claim_finish()) Finish(status);
  }

  void write_snapshot() {
    const session::Snapshot s = session_->snapshot();
    snapshot_.Clear();
    fill(s.info, snapshot_.mutable_info());
    *snapshot_.mutable_force_n() = to_proto(s.force_n);
    *snapshot_.mutable_u_ref_mps() = to_proto(s.u_ref_mps);
    *snapshot_.mutable_temp_goal_m() = to_proto(s.temp_goal_m);
    for (const auto& [id, o] : s.obstacles) {
      v1::DynamicObstacle* d = snapshot_.add_obstacles();
      d->set_id(id);
      d->mutable_circle()->set_x_m(o.center.x());
      d->mutable_circle()->set_y_m(o.center.y());
      d->mutable_circle()->set_radius_m(o.radius_m);
      *d->mutable_velocity_mps() = to_proto(o.velocity_mps);
    }
    for (const std::string& e : s.events) snapshot_.add_events(e);
    if (s.info.path_id != sent_path_) {  // The path itself only when it changed.
      for (const geometry::Pose2& p : session_->current_path()) *snapshot_.add_path() = to_proto(p);
      sent_path_ = s.info.path_id;
    }
    if (state_.begin_write()) StartWrite(&snapshot_);
  }

  CoNavService& svc_;
  std::shared_ptr<session::Session> session_;
  bool registered_ = false;
  std::atomic<bool> cancelled_{false};
  StreamState state_;
  std::chrono::nanoseconds period_{100'000'000};
  planning::NodeId sent_path_ = planning::kNoNode;
  grpc::Alarm alarm_;
  v1::SessionSnapshot snapshot_;
};

}  // namespace

CoNavService::CoNavService(session::SessionManager& manager, ServiceHooks hooks)
    : manager_(manager), hooks_(std::move(hooks)) {
  if (hooks_.on_plan) manager_.set_plan_observer(hooks_.on_plan);
}

CoNavService::~CoNavService() = default;

Status CoNavService::failed(const Status& s) const {
  if (hooks_.on_error) hooks_.on_error(s.error_code());
  return s;
}

void CoNavService::add_stream(StoppableStream* s) {
  const std::lock_guard lock(streams_mutex_);
  streams_.insert(s);
}

void CoNavService::remove_stream(StoppableStream* s) {
  const std::lock_guard lock(streams_mutex_);
  streams_.erase(s);
}

std::size_t CoNavService::open_streams() const {
  const std::lock_guard lock(streams_mutex_);
  return streams_.size();
}

void CoNavService::begin_shutdown() {
  shutting_down_ = true;
  manager_.shutdown();
  const std::lock_guard lock(streams_mutex_);
  for (StoppableStream* s : streams_) {
    s->stop(Status(StatusCode::UNAVAILABLE, "the server is shutting down"));
  }
}

grpc::ServerUnaryReactor* CoNavService::UploadMap(grpc::CallbackServerContext* ctx,
                                                  const v1::UploadMapRequest* req,
                                                  v1::MapInfo* resp) {
  return unary(*this, ctx, [&] {
    const geometry::Map map = from_proto(req->map());
    resp->set_map_id(manager_.maps().upload(map, req->map().name()));
    *resp->mutable_map() = req->map();
  });
}

grpc::ServerUnaryReactor* CoNavService::ListMaps(grpc::CallbackServerContext* ctx,
                                                 const v1::ListMapsRequest*,
                                                 v1::ListMapsResponse* resp) {
  return unary(*this, ctx, [&] {
    for (const auto& e : manager_.maps().list()) {
      v1::MapInfo* m = resp->add_maps();
      m->set_map_id(e.id);
      *m->mutable_map() = to_proto(e.map, e.name);
    }
  });
}

grpc::ServerUnaryReactor* CoNavService::CreateSession(grpc::CallbackServerContext* ctx,
                                                      const v1::CreateSessionRequest* req,
                                                      v1::CreateSessionResponse* resp) {
  return unary(*this, ctx, [&] {
    session::SessionRequest r;
    r.map_id = req->map_id().empty() ? "default" : req->map_id();
    r.start = checked_pose(req->start(), "start");
    r.goal = checked_pose(req->goal(), "goal");
    const v1::PlannerOverrides& p = req->planner();
    if (p.has_max_nodes()) r.max_nodes = p.max_nodes();
    if (p.has_seed()) r.seed = p.seed();
    if (p.has_clearance_m()) r.clearance_m = p.clearance_m();
    const v1::GuidanceOverrides& g = req->guidance();
    if (g.mode() == v1::GUIDANCE_MODE_CLF_CBF) r.mode = guidance::GuidanceMode::kClfCbf;
    if (g.mode() == v1::GUIDANCE_MODE_CLF_ONLY) r.mode = guidance::GuidanceMode::kClfOnly;
    if (g.has_k_f()) r.k_f = g.k_f();
    if (g.has_max_speed_mps()) r.max_speed_mps = g.max_speed_mps();
    if (g.has_d_max_m()) r.d_max_m = g.d_max_m();
    if (g.has_q()) r.q = g.q();
    if (g.has_d_safe_m2()) r.d_safe_m2 = g.d_safe_m2();
    if (g.has_use_obstacle_velocity()) r.use_obstacle_velocity = g.use_obstacle_velocity();
    if (g.has_turn_toward_safe_velocity()) {
      r.turn_toward_safe_velocity = g.turn_toward_safe_velocity();
    }
    const session::SessionManager::Created c = manager_.create(r);
    resp->set_session_id(c.id);
    resp->set_token(c.token);
    fill(c.session->info(), resp->mutable_info());
    if (hooks_.on_sessions) hooks_.on_sessions(manager_.list().size());
  });
}

grpc::ServerUnaryReactor* CoNavService::GetSession(grpc::CallbackServerContext* ctx,
                                                   const v1::GetSessionRequest* req,
                                                   v1::SessionInfo* resp) {
  return unary(*this, ctx, [&] { fill(manager_.find(req->session_id())->info(), resp); });
}

grpc::ServerUnaryReactor* CoNavService::ListSessions(grpc::CallbackServerContext* ctx,
                                                     const v1::ListSessionsRequest*,
                                                     v1::ListSessionsResponse* resp) {
  return unary(*this, ctx, [&] {
    for (const auto& s : manager_.list()) fill(s->info(), resp->add_sessions());
  });
}

grpc::ServerUnaryReactor* CoNavService::CloseSession(grpc::CallbackServerContext* ctx,
                                                     const v1::CloseSessionRequest*,
                                                     v1::CloseSessionResponse*) {
  return unary(*this, ctx, [&] {
    manager_.close(metadata(ctx, "x-conav-session"), metadata(ctx, "x-conav-token"));
    if (hooks_.on_sessions) hooks_.on_sessions(manager_.list().size());
  });
}

grpc::ServerUnaryReactor* CoNavService::UpdateObstacles(grpc::CallbackServerContext* ctx,
                                                        const v1::UpdateObstaclesRequest* req,
                                                        v1::UpdateObstaclesResponse* resp) {
  return unary(*this, ctx, [&] {
    const auto s = authorize(*this, ctx);
    if (req->obstacles_size() > 1000) {
      throw ServiceError(ErrorCode::kInvalidArgument, "at most 1000 dynamic obstacles, got " +
                                                          std::to_string(req->obstacles_size()));
    }
    std::vector<std::pair<std::uint32_t, guidance::MovingCircle>> obs;
    for (const v1::DynamicObstacle& o : req->obstacles()) {
      const v1::Circle& c = o.circle();
      const double values[] = {c.x_m(), c.y_m(), c.radius_m(), o.velocity_mps().x(),
                               o.velocity_mps().y()};
      for (double v : values) {
        if (!std::isfinite(v)) {
          throw ServiceError(ErrorCode::kInvalidArgument,
                             "obstacle " + std::to_string(o.id()) + " has a non-finite value");
        }
      }
      if (!(c.radius_m() > 0.0)) {
        throw ServiceError(ErrorCode::kInvalidArgument,
                           "obstacle " + std::to_string(o.id()) + " needs a positive radius");
      }
      obs.push_back({o.id(),
                     {Eigen::Vector2d(c.x_m(), c.y_m()), c.radius_m(),
                      Eigen::Vector2d(o.velocity_mps().x(), o.velocity_mps().y())}});
    }
    resp->set_count(static_cast<std::uint32_t>(obs.size()));
    s->set_obstacles(std::move(obs));
  });
}

grpc::ServerUnaryReactor* CoNavService::GetTree(grpc::CallbackServerContext* ctx,
                                                const v1::GetTreeRequest* req,
                                                v1::TreeResponse* resp) {
  return unary(*this, ctx, [&] {
    const auto s = manager_.find(req->session_id());
    const auto tree = s->tree();
    if (!tree) {
      throw ServiceError(ErrorCode::kFailedPrecondition, "session '" + req->session_id() +
                                                             "' has no tree yet (still planning or "
                                                             "failed); see GetSession");
    }
    const planning::Tree& t = tree->tree();
    for (planning::NodeId id = 0; id < t.size(); ++id) {
      const planning::TreeNode& n = t.node(id);
      v1::TreeNode* out = resp->add_nodes();
      out->set_id(id);
      *out->mutable_pose() = to_proto(n.pose);
      out->set_parent(n.parent == planning::kNoNode ? -1 : static_cast<int>(n.parent));
      out->set_cost(n.cost);
      for (const geometry::Pose2& p : n.edge) *out->add_edge() = to_proto(p);
    }
    for (const geometry::Pose2& p : s->current_path()) *resp->add_path() = to_proto(p);
    resp->set_start_node(tree->has_path() ? static_cast<int>(tree->start_node()) : -1);
  });
}

grpc::ServerBidiReactor<v1::PilotCommand, v1::GuidanceReply>* CoNavService::Pilot(
    grpc::CallbackServerContext* ctx) {
  return new PilotReactor(*this, ctx);
}

grpc::ServerBidiReactor<v1::RobotState, v1::DriveCommand>* CoNavService::Robot(
    grpc::CallbackServerContext* ctx) {
  return new RobotReactor(*this, ctx);
}

grpc::ServerWriteReactor<v1::SessionSnapshot>* CoNavService::Watch(grpc::CallbackServerContext*,
                                                                   const v1::WatchRequest* req) {
  return new WatchReactor(*this, req);
}

}  // namespace conav::service
