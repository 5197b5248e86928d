#include "server/session/session_manager.h"

#include <cmath>
#include <sstream>

#include "server/core/common/check.h"
#include "server/session/service_error.h"

namespace conav::session {
namespace {

[[noreturn]] void invalid(const std::string& what) {
  throw ServiceError(ErrorCode::kInvalidArgument, what);
}

}  // namespace

void validate(const ServerParams& p) {
  planning::validate(p.planner);
  guidance::validate(p.guidance);
  CONAV_THROW_UNLESS(p.planner_threads >= 1 && p.planner_threads <= 64,
                     "server: planner_threads must be in [1, 64], got " << p.planner_threads);
  CONAV_THROW_UNLESS(std::isfinite(p.pilot_timeout_s) && p.pilot_timeout_s > 0.0,
                     "server: pilot_timeout_s must be > 0, got " << p.pilot_timeout_s);
  CONAV_THROW_UNLESS(p.max_sessions >= 1, "server: max_sessions must be >= 1");
  CONAV_THROW_UNLESS(p.max_queued_plans >= 1, "server: max_queued_plans must be >= 1");
  CONAV_THROW_UNLESS(p.max_sessions_per_key >= 1, "server: max_sessions_per_key must be >= 1");
  CONAV_THROW_UNLESS(p.max_watchers >= 1 && p.max_watchers_per_session >= 1,
                     "server: max_watchers and max_watchers_per_session must be >= 1");
  CONAV_THROW_UNLESS(
      std::isfinite(p.max_prediction_s) && p.max_prediction_s >= 0.0 && p.max_prediction_s <= 10.0,
      "server: max_prediction_s must be in [0, 10], got " << p.max_prediction_s);
  CONAV_THROW_UNLESS(std::isfinite(p.robot_timeout_s) && p.robot_timeout_s > 0.0,
                     "server: robot_timeout_s must be > 0, got " << p.robot_timeout_s);
  CONAV_THROW_UNLESS(p.max_tree_nodes >= 2, "server: max_tree_nodes must be >= 2");
  CONAV_THROW_UNLESS(std::isfinite(p.session_idle_ttl_s) && p.session_idle_ttl_s > 0.0,
                     "server: session_idle_ttl_s must be > 0, got " << p.session_idle_ttl_s);
  CONAV_THROW_UNLESS(p.planner.max_nodes <= p.max_tree_nodes,
                     "server: planner.max_nodes (" << p.planner.max_nodes
                                                   << ") must not exceed max_tree_nodes ("
                                                   << p.max_tree_nodes << ")");
}

SessionManager::SessionManager(const ServerParams& params, const Clock& clock, ApiKeys keys)
    : params_(params),
      keys_(std::move(keys)),
      clock_(clock),
      maps_(params.max_maps_per_key),
      pool_((validate(params), params.planner_threads), params.max_queued_plans),
      cache_(pool_, params.tree_cache_mb * 1024 * 1024) {}

SessionManager::~SessionManager() {
  // A plan still running would finish into cache_, which is destroyed before pool_: stop it
  // (and drop queued ones) while everything is alive.
  cache_.cancel();
  pool_.stop();
}

Caller SessionManager::caller(std::string_view api_key) const {
  if (!keys_.enabled()) return kOpenCaller;
  if (api_key.empty()) {
    throw ServiceError(ErrorCode::kUnauthenticated,
                       "this call needs an API key: send it in the x-conav-api-key metadata");
  }
  if (std::optional<Caller> c = keys_.find(api_key)) return *c;
  throw ServiceError(ErrorCode::kUnauthenticated, "unknown API key");
}

SessionManager::Created SessionManager::create(const SessionRequest& r, const Caller& caller) {
  const geometry::Map map = maps_.get(r.map_id, caller);
  Session::Settings s;
  s.guidance = r.guidance;
  s.planner = r.planner;
  s.pilot_timeout_s = params_.pilot_timeout_s;
  s.robot_timeout_s = params_.robot_timeout_s;
  s.max_prediction_s = params_.max_prediction_s;
  if (s.planner.max_nodes < 2 || s.planner.max_nodes > params_.max_tree_nodes) {
    invalid("planner.max_nodes must be in [2, " + std::to_string(params_.max_tree_nodes) +
            "], got " + std::to_string(s.planner.max_nodes));
  }
  if (s.guidance.mode == guidance::GuidanceMode::kDirect) {
    invalid("guidance mode 'direct' has no tree and is for simulation only");
  }
  geometry::Scenario scenario{r.map_id, map, r.start, r.goal};
  try {
    planning::validate(s.planner);
    guidance::validate(s.guidance);
    geometry::validate_scenario(scenario, s.planner.clearance_m);
  } catch (const std::invalid_argument& e) {
    invalid(e.what());
  }

  std::shared_ptr<Session> session;
  Created created;
  {
    const std::lock_guard lock(mutex_);
    if (shutting_down_) throw ServiceError(ErrorCode::kUnavailable, "the server is shutting down");
    if (sessions_.size() >= params_.max_sessions) {
      throw ServiceError(ErrorCode::kResourceExhausted, "the server holds its limit of " +
                                                            std::to_string(params_.max_sessions) +
                                                            " sessions; close some first");
    }
    std::size_t own = 0;
    for (const auto& [id, other] : sessions_) own += other->owner() == caller.name ? 1 : 0;
    if (own >= params_.max_sessions_per_key) {
      throw ServiceError(ErrorCode::kResourceExhausted,
                         "'" + caller.name + "' holds its limit of " +
                             std::to_string(params_.max_sessions_per_key) +
                             " sessions; close some first");
    }
    // Each drawn on its own from the OS's cryptographic source: knowing ids (ListSessions
    // shows them) tells nothing of any token.
    do {
      created.id = random_hex(kSessionIdBytes, "s");
    } while (sessions_.contains(created.id));
    created.token = random_hex(kTokenBytes);
    created.watch_token = random_hex(kTokenBytes);
    session = std::make_shared<Session>(created.id, created.token, created.watch_token, caller.name,
                                        r.map_id, scenario, s, clock_);
    sessions_[created.id] = session;
  }
  created.session = session;
  // Outside the lock: a cached tree calls back at once, on this thread.
  std::weak_ptr<Session> weak = session;
  const std::string key = TreeCache::key(r.map_id, r.goal, s.planner);
  const std::string id = created.id;
  try {
    const TreeCache::Ticket ticket =
        cache_.acquire(key, scenario, s.planner, caller.name,
                       [this, weak, id](std::shared_ptr<const TreeOutcome> outcome, bool shared) {
                         {
                           const std::lock_guard lock(mutex_);
                           waits_.erase(id);
                         }
                         if (auto live = weak.lock()) live->on_tree(outcome, shared);
                       });
    const std::lock_guard lock(mutex_);
    if (session->info().state == SessionState::kPlanning) waits_[id] = {key, ticket};
  } catch (const ServiceError&) {
    const std::lock_guard lock(mutex_);
    sessions_.erase(id);
    throw;
  }
  return created;
}

std::shared_ptr<Session> SessionManager::find(const std::string& id) const {
  const std::lock_guard lock(mutex_);
  const auto it = sessions_.find(id);
  if (it == sessions_.end()) {
    throw ServiceError(ErrorCode::kNotFound, "no session '" + id + "'; ListSessions shows them");
  }
  return it->second;
}

std::shared_ptr<Session> SessionManager::authorize(const SessionCredentials& c, Need need) const {
  if (c.session_id.empty()) {
    throw ServiceError(ErrorCode::kInvalidArgument,
                       "no session id: send it in the x-conav-session metadata");
  }
  std::shared_ptr<Session> s = find(c.session_id);
  if (!c.token.empty()) {
    const Session::Access a = s->access(c.token);
    if (a == Session::Access::kNone) {
      throw ServiceError(ErrorCode::kUnauthenticated,
                         "wrong token for session '" + c.session_id +
                             "': send CreateSession's token (or watch_token) in x-conav-token");
    }
    if (a == Session::Access::kWatch && need != Need::kWatch) {
      throw ServiceError(ErrorCode::kPermissionDenied, "a watch token only observes session '" +
                                                           c.session_id +
                                                           "'; this call needs its session token");
    }
    return s;
  }
  if (c.api_key.empty() || !keys_.enabled()) {
    throw ServiceError(ErrorCode::kUnauthenticated,
                       "no credential for session '" + c.session_id +
                           "': send its token in x-conav-token (or an API key in x-conav-api-key)");
  }
  const Caller who = caller(c.api_key);
  if (need == Need::kDrive) {
    throw ServiceError(ErrorCode::kPermissionDenied,
                       "an API key does not drive a session: use the session's token");
  }
  if (who.role != Role::kAdmin && who.name != s->owner()) {
    throw ServiceError(ErrorCode::kPermissionDenied,
                       "session '" + c.session_id + "' belongs to another API key");
  }
  return s;
}

std::vector<std::shared_ptr<Session>> SessionManager::list(const Caller& caller) const {
  const std::lock_guard lock(mutex_);
  std::vector<std::shared_ptr<Session>> out;
  for (const auto& [id, s] : sessions_) {
    if (caller.role == Role::kAdmin || s->owner() == caller.name) out.push_back(s);
  }
  return out;
}

std::vector<std::shared_ptr<Session>> SessionManager::all() const {
  const std::lock_guard lock(mutex_);
  std::vector<std::shared_ptr<Session>> out;
  for (const auto& [id, s] : sessions_) out.push_back(s);
  return out;
}

std::shared_ptr<Session> SessionManager::close(const SessionCredentials& c) {
  std::shared_ptr<Session> s = authorize(c, Need::kClose);
  s->close();
  release_plan(*s);
  const std::lock_guard lock(mutex_);
  sessions_.erase(c.session_id);
  return s;
}

void SessionManager::release_plan(const Session& s) {
  std::optional<std::pair<std::string, TreeCache::Ticket>> wait;
  {
    const std::lock_guard lock(mutex_);
    const auto it = waits_.find(s.id());
    if (it == waits_.end()) return;
    wait = it->second;
    waits_.erase(it);
  }
  cache_.cancel_wait(wait->first, wait->second);
}

SessionManager::Usage SessionManager::usage() const {
  Usage u;
  {
    const std::lock_guard lock(mutex_);
    u.sessions = sessions_.size();
    for (const auto& [id, s] : sessions_) u.watchers += s->info().watchers;
  }
  u.maps = maps_.uploaded();
  u.trees = cache_.usage();
  u.planning_queue = pool_.queued();
  return u;
}

std::vector<std::shared_ptr<Session>> SessionManager::expire_idle() {
  const TimePoint now = clock_.now();
  const auto ttl = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(params_.session_idle_ttl_s));
  std::vector<std::shared_ptr<Session>> expired;
  {
    const std::lock_guard lock(mutex_);
    for (auto it = sessions_.begin(); it != sessions_.end();) {
      const std::optional<TimePoint> idle = it->second->idle_since();
      if (idle && now - *idle > ttl) {
        it->second->close();
        expired.push_back(it->second);
        it = sessions_.erase(it);
      } else {
        ++it;
      }
    }
  }
  for (const auto& s : expired) release_plan(*s);
  return expired;
}

void SessionManager::shutdown() {
  cache_.cancel();
  const std::lock_guard lock(mutex_);
  shutting_down_ = true;
  for (const auto& [id, s] : sessions_) s->close();
}

}  // namespace conav::session
