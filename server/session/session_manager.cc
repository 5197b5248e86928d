#include "server/session/session_manager.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <sstream>

#include "server/core/common/check.h"
#include "server/session/service_error.h"
#include "server/session/store_take_up.h"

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
  CONAV_THROW_UNLESS(
      parse_thread_priority(p.planner_priority).has_value(),
      "server: planner_priority must be normal, batch or idle, got '" << p.planner_priority << "'");
  CONAV_THROW_UNLESS(parse_thread_priority(p.background_priority).has_value(),
                     "server: background_priority must be normal, batch or idle, got '"
                         << p.background_priority << "'");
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
  CONAV_THROW_UNLESS(
      std::all_of(p.replica_name.begin(), p.replica_name.end(),
                  [](char c) {
                    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ||
                           c == '.';
                  }) &&
          p.replica_name.size() <= 64,
      "server: replica_name must be at most 64 letters, digits, '-', '_' or '.', got '"
          << p.replica_name << "'");
  CONAV_THROW_UNLESS(std::isfinite(p.lease_s) && p.lease_s > 0.0 && p.lease_s <= 60.0,
                     "server: lease_s must be in (0, 60], got " << p.lease_s);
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
      pool_((validate(params), params.planner_threads), params.max_queued_plans,
            *parse_thread_priority(params.planner_priority)),
      cache_(pool_, params.tree_cache_mb * 1024 * 1024) {}

SessionManager::~SessionManager() {
  // No more turns (they hand sessions over), but the leases stay known: the writer's last
  // flush writes only what this replica leases.
  if (leases_) leases_->stop();
  writer_.reset();
  leases_.reset();  // Its last flush reads the sessions: before anything else goes.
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

Session::Settings SessionManager::session_settings(const SessionRequest& r) const {
  Session::Settings s;
  s.guidance = r.guidance;
  s.planner = r.planner;
  s.pilot_timeout_s = params_.pilot_timeout_s;
  s.robot_timeout_s = params_.robot_timeout_s;
  s.max_prediction_s = params_.max_prediction_s;
  s.record = r.record;
  return s;
}

namespace {

/// The checks every session's parameters and poses pass, new or restored.
/// @throws ServiceError(kInvalidArgument).
void check_session(const Session::Settings& s, const geometry::Scenario& scenario,
                   std::size_t max_tree_nodes) {
  if (s.planner.max_nodes < 2 || s.planner.max_nodes > max_tree_nodes) {
    invalid("planner.max_nodes must be in [2, " + std::to_string(max_tree_nodes) + "], got " +
            std::to_string(s.planner.max_nodes));
  }
  if (s.guidance.mode == guidance::GuidanceMode::kDirect) {
    invalid("guidance mode 'direct' has no tree and is for simulation only");
  }
  try {
    planning::validate(s.planner);
    guidance::validate(s.guidance);
    geometry::validate_scenario(scenario, s.planner.clearance_m);
  } catch (const std::invalid_argument& e) {
    invalid(e.what());
  }
}

double unix_now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace

SessionManager::Created SessionManager::create(const SessionRequest& r, const Caller& caller) {
  const geometry::Map map = maps_.get(r.map_id, caller);
  const Session::Settings s = session_settings(r);
  geometry::Scenario scenario{r.map_id, map, r.start, r.goal};
  check_session(s, scenario, params_.max_tree_nodes);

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
  try {
    if (store_ && store_->shared()) {
      // Before the client hears of it: its next call may reach another replica, which reads
      // the session from the store.
      try {
        SessionRecord first = session->record(unix_now_s());
        first.written_by = params_.replica_name;
        store_->apply({{first}, {}, {}, {}});
      } catch (const StoreError& e) {
        throw ServiceError(ErrorCode::kUnavailable,
                           std::string("the session store refused the new session: ") + e.what());
      }
    }
    start_plan(session, r.start, caller.name);
  } catch (const ServiceError&) {
    const std::lock_guard lock(mutex_);
    sessions_.erase(created.id);
    throw;
  }
  // A server of its own store writes the new session now too, not at the writer's next
  // period: a crash right after the client heard of it must not lose it. Best effort: a store
  // that refuses keeps the writer's retries.
  if (writer_ && !(store_ && store_->shared())) writer_->flush();
  return created;
}

void SessionManager::start_plan(const std::shared_ptr<Session>& session,
                                const geometry::Pose2& tree_start, const std::string& owner) {
  // Outside the lock: a cached tree calls back at once, on this thread.
  std::weak_ptr<Session> weak = session;
  const geometry::Scenario& own = session->scenario();
  const planning::PlannerParams& planner = session->settings().planner;
  const std::string key = TreeCache::key(session->map_id(), own.goal, planner);
  const geometry::Scenario grown{own.name, own.map, tree_start, own.goal};
  const std::string id = session->id();
  const TreeCache::Ticket ticket =
      cache_.acquire(key, grown, planner, owner,
                     [this, weak, id](std::shared_ptr<const TreeOutcome> outcome, bool shared) {
                       {
                         const std::lock_guard lock(mutex_);
                         waits_.erase(id);
                       }
                       if (auto live = weak.lock()) live->on_tree(outcome, shared);
                     });
  const std::lock_guard lock(mutex_);
  if (!session->has_tree()) waits_[id] = {key, ticket};
}

void SessionManager::restore(const SessionRecord& r, double idle_s) {
  SessionRequest request;
  request.planner = r.planner;
  request.guidance = r.guidance;
  const Session::Settings s = session_settings(request);
  check_session(s, {r.map_id, r.map, r.start, r.goal}, params_.max_tree_nodes);
  auto session = std::make_shared<Session>(r, s, clock_, idle_s);
  {
    const std::lock_guard lock(mutex_);
    if (sessions_.contains(r.id)) return;
    sessions_[r.id] = session;
  }
  // A failed plan stays failed (the planner would fail the same way again).
  if (r.state == SessionState::kFailed) return;
  try {
    start_plan(session, r.tree_start, r.owner);
  } catch (const ServiceError&) {
    const std::lock_guard lock(mutex_);
    sessions_.erase(r.id);
    throw;
  }
}

SessionManager::Restored SessionManager::use_store(SessionStore& store,
                                                   StoreWriter::Reporter report,
                                                   std::chrono::milliseconds period) {
  Restored out;
  store_ = &store;
  const StoreTakeUp take_up = StoreTakeUp::read(store, params_.session_idle_ttl_s, unix_now_s());
  for (const MapRecord& m : take_up.maps) {
    maps_.restore(m);
    ++out.maps;
  }
  for (const std::string& id : take_up.unreadable)
    out.skipped.push_back(id + ": unreadable record");
  for (const auto& [record, idle_s] : take_up.sessions) {
    try {
      restore(record, idle_s);
      ++out.sessions;
    } catch (const std::exception& e) {
      out.skipped.push_back(record.id + ": " + e.what());
    }
  }
  if (!take_up.expired.empty()) store.apply({{}, take_up.expired, {}, {}});
  out.expired = take_up.expired.size();
  // The leases before the writer: its thread asks them what it may write from its first turn.
  if (store.shared()) {
    // What an operator reads in the log when a session leaves this replica.
    leases_ = std::make_unique<LeaseKeeper>(
        store, params_.replica_name, params_.lease_s, clock_,
        [this, report](const std::string& id, LeaseKeeper::Loss why) {
          hand_over(id);
          if (!report) return;
          report(why == LeaseKeeper::Loss::kHandedOver
                     ? "session " + id + " handed over: another replica was asked for it"
                     : "session " + id + " given up: its lease was not renewed in time",
                 false);
        });
    leases_->start();
  }
  writer_ = std::make_unique<StoreWriter>(
      store, clock_, [this] { return writable(); }, std::move(report), period, params_.replica_name,
      *parse_thread_priority(params_.background_priority));
  maps_.set_listener({[w = writer_.get()](MapRecord m) { w->map_stored(std::move(m)); },
                      [w = writer_.get()](const std::string& id) { w->map_removed(id); }});
  return out;
}

std::optional<StoreWriter::Stats> SessionManager::store_stats() const {
  if (!writer_) return std::nullopt;
  return writer_->stats();
}

std::optional<LeaseKeeper::Stats> SessionManager::lease_stats() const {
  if (!leases_) return std::nullopt;
  return leases_->stats();
}

bool SessionManager::flush_store() { return writer_ ? writer_->flush() : true; }

std::shared_ptr<Session> SessionManager::find(const std::string& id) const {
  {
    const std::lock_guard lock(mutex_);
    const auto it = sessions_.find(id);
    if (it != sessions_.end()) return it->second;
  }
  if (store_ && store_->shared()) {
    // Another replica made it, or served it before: any replica answers any session.
    std::optional<SessionRecord> r;
    try {
      r = store_->load_session(id);
    } catch (const StoreError& e) {
      throw ServiceError(
          ErrorCode::kUnavailable,
          "session '" + id + "' is not here and the store did not answer: " + e.what());
    }
    if (r) {
      try {
        // const: the manager's sessions are a cache of the store's here.
        const_cast<SessionManager*>(this)->restore(*r, 0.0);
      } catch (const std::invalid_argument& e) {
        throw ServiceError(ErrorCode::kFailedPrecondition,
                           "session '" + id + "' in the store cannot be used: " + e.what());
      }
      const std::lock_guard lock(mutex_);
      if (const auto it = sessions_.find(id); it != sessions_.end()) return it->second;
    }
  }
  throw ServiceError(ErrorCode::kNotFound, "no session '" + id + "'; ListSessions shows them");
}

std::shared_ptr<Session> SessionManager::claim(const std::shared_ptr<Session>& s) {
  if (!leases_) return s;
  // One claim at a time: a second stream must not get the copy the first is replacing.
  const std::lock_guard claim_lock(claim_mutex_);
  std::shared_ptr<const LeaseDeadline> deadline;
  // The copy returned drives under the lease from now on (never past its deadline).
  const auto leased = [&deadline](std::shared_ptr<Session> copy) {
    copy->set_lease(deadline);
    return copy;
  };
  if (leases_->claim(s->id(), &deadline) == LeaseKeeper::Claim::kAlreadyHeld) {
    // The copy to drive is the one held now: a stream that found the session before another
    // stream's claim took up a newer record must not attach to the old, closed copy.
    std::shared_ptr<Session> held = s;
    {
      const std::lock_guard lock(mutex_);
      if (const auto it = sessions_.find(s->id()); it != sessions_.end()) held = it->second;
    }
    return leased(std::move(held));
  }
  std::optional<SessionRecord> newest;
  try {
    newest = store_->load_session(s->id());
  } catch (const StoreError& e) {
    leases_->abandon(s->id());
    throw ServiceError(ErrorCode::kUnavailable,
                       "the session store did not answer for the lease: " + std::string(e.what()));
  }
  if (!newest) {  // Closed by another replica meanwhile.
    leases_->abandon(s->id());
    s->close();
    const std::lock_guard lock(mutex_);
    sessions_.erase(s->id());
    throw ServiceError(ErrorCode::kNotFound, "session '" + s->id() + "' was closed");
  }
  // This copy is the newest unless another replica wrote the session since it was made.
  if (newest->written_by == params_.replica_name ||
      newest->written_unix_s <= s->restored_from_unix_s()) {
    return leased(s);
  }
  // Another replica drove it since this copy was made: take up its newest record.
  s->hand_over();
  {
    const std::lock_guard lock(mutex_);
    sessions_.erase(s->id());
  }
  release_plan(*s);
  try {
    restore(*newest, 0.0);
  } catch (const std::invalid_argument& e) {
    leases_->abandon(s->id());
    throw ServiceError(ErrorCode::kFailedPrecondition,
                       "session '" + s->id() + "' in the store cannot be used: " + e.what());
  }
  std::shared_ptr<Session> taken_up;
  {
    const std::lock_guard lock(mutex_);
    taken_up = sessions_.at(s->id());
  }
  return leased(std::move(taken_up));
}

void SessionManager::release(const Session& s) {
  // Kept a turn past the last stream: a robot that reconnects at once (a blip) finds it still
  // here, and the writer still writes what the stream last changed.
  if (leases_) leases_->release(s.id());
}

void SessionManager::hand_over(const std::string& id) {
  std::shared_ptr<Session> s;
  {
    const std::lock_guard lock(mutex_);
    if (const auto it = sessions_.find(id); it != sessions_.end()) {
      s = it->second;
      sessions_.erase(it);
    }
  }
  if (s) s->hand_over();  // Its streams end; another replica may have it.
}

std::vector<std::shared_ptr<Session>> SessionManager::writable() const {
  std::vector<std::shared_ptr<Session>> out = all();
  if (!leases_) return out;
  // Not past the lease's deadline either: a replica whose renewals hang, or that wakes from a
  // stop, must not write over what the next replica wrote meanwhile.
  const TimePoint now = clock_.now();
  std::erase_if(out, [&](const std::shared_ptr<Session>& s) {
    // The session's own deadline first: holds() waits while a renewal hangs.
    return !s->lease_holds(now) || !leases_->holds(s->id());
  });
  return out;
}

std::vector<SessionInfo> SessionManager::list_info(const Caller& caller) const {
  std::vector<SessionInfo> out;
  std::set<std::string> here;
  for (const auto& s : list(caller)) {
    out.push_back(s->info());
    here.insert(s->id());
  }
  if (!store_ || !store_->shared()) return out;
  std::vector<SessionRecord> records;
  try {
    records = store_->load_sessions(nullptr);
  } catch (const StoreError& e) {
    throw ServiceError(ErrorCode::kUnavailable,
                       "the session store did not answer: " + std::string(e.what()));
  }
  for (const SessionRecord& r : records) {
    if (here.contains(r.id)) continue;
    if (caller.role != Role::kAdmin && r.owner != caller.name) continue;
    SessionInfo i;
    i.id = r.id;
    i.map_id = r.map_id;
    i.state = r.state;
    i.start = r.start;
    i.goal = r.goal;
    i.robot_pose = r.robot_pose;
    i.tree_nodes = r.tree_nodes;
    i.path_id = r.path_id;
    i.failure = r.failure;
    i.pilot_connected = r.idle_since_unix_s == 0.0;  // Some stream was attached, there.
    out.push_back(i);
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  return out;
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
  {
    const std::lock_guard lock(mutex_);
    sessions_.erase(c.session_id);
  }
  if (writer_) writer_->removed(c.session_id);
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
  if (writer_ && store_->shared()) {
    // This copy idled here, but another replica may have served the session meanwhile: the
    // copy goes, and the record only when the store's own idle time says so (sweep_store).
    sweep_store();
  } else if (writer_) {
    for (const auto& s : expired) writer_->removed(s->id());
  }
  return expired;
}

void SessionManager::sweep_store() {
  // Sessions no replica holds in memory expire only here; once a minute is enough.
  const auto now = std::chrono::steady_clock::now();
  if (now - last_sweep_ < std::chrono::seconds(60)) return;
  last_sweep_ = now;
  try {
    const double wall = unix_now_s();
    for (const SessionRecord& r : store_->load_sessions(nullptr)) {
      if (idle_seconds(r, wall) <= params_.session_idle_ttl_s) continue;
      if (store_->acquire_lease(r.id, params_.replica_name, params_.lease_s)) {
        writer_->removed(r.id);
      }
    }
  } catch (const StoreError&) {
    // The writer reports a failing store; the next sweep tries again.
  }
}

void SessionManager::shutdown() {
  // The sessions stay in the store as they are now: closed ones are never written, so close
  // them before the cancelled plans fail them.
  if (writer_) writer_->flush();
  {
    const std::lock_guard lock(mutex_);
    shutting_down_ = true;
    for (const auto& [id, s] : sessions_) s->close();
  }
  cache_.cancel();
}

}  // namespace conav::session
