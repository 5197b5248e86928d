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
  CONAV_THROW_UNLESS(p.max_tree_nodes >= 2, "server: max_tree_nodes must be >= 2");
  CONAV_THROW_UNLESS(p.planner.max_nodes <= p.max_tree_nodes,
                     "server: planner.max_nodes (" << p.planner.max_nodes
                                                   << ") must not exceed max_tree_nodes ("
                                                   << p.max_tree_nodes << ")");
}

SessionManager::SessionManager(const ServerParams& params, const Clock& clock)
    : params_(params),
      clock_(clock),
      rng_(std::random_device{}()),
      pool_((validate(params), params.planner_threads)),
      cache_(pool_) {}

SessionManager::~SessionManager() {
  // A plan still running would finish into cache_, which is destroyed before pool_: stop it
  // (and drop queued ones) while everything is alive.
  cache_.cancel();
  pool_.stop();
}

std::string SessionManager::random_hex(std::size_t bytes) {
  static const char* kHex = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < bytes; ++i) {
    const auto b = static_cast<unsigned>(rng_() & 0xFF);
    out += kHex[b >> 4];
    out += kHex[b & 0xF];
  }
  return out;
}

SessionManager::Created SessionManager::create(const SessionRequest& r) {
  const std::optional<geometry::Map> map = maps_.get(r.map_id);
  if (!map) {
    throw ServiceError(
        ErrorCode::kNotFound,
        "no map '" + r.map_id + "'; ListMaps shows the ids (built-ins: default, trap)");
  }
  Session::Settings s;
  s.guidance = r.guidance;
  s.planner = r.planner;
  s.pilot_timeout_s = params_.pilot_timeout_s;
  if (s.planner.max_nodes < 2 || s.planner.max_nodes > params_.max_tree_nodes) {
    invalid("planner.max_nodes must be in [2, " + std::to_string(params_.max_tree_nodes) +
            "], got " + std::to_string(s.planner.max_nodes));
  }
  if (s.guidance.mode == guidance::GuidanceMode::kDirect) {
    invalid("guidance mode 'direct' has no tree and is for simulation only");
  }
  geometry::Scenario scenario{r.map_id, *map, r.start, r.goal};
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
    // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on a chain of + here.
    created.id = "s";
    created.id += std::to_string(next_id_++);
    created.id += '-';
    created.id += random_hex(4);
    created.token = random_hex(16);
    session = std::make_shared<Session>(created.id, created.token, r.map_id, scenario, s, clock_);
    sessions_[created.id] = session;
  }
  created.session = session;
  // Outside the lock: a cached tree calls back at once, on this thread.
  std::weak_ptr<Session> weak = session;
  cache_.acquire(TreeCache::key(r.map_id, r.goal, s.planner), scenario, s.planner,
                 [weak](std::shared_ptr<const TreeOutcome> outcome, bool shared) {
                   if (auto live = weak.lock()) live->on_tree(outcome, shared);
                 });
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

std::shared_ptr<Session> SessionManager::authorize(const std::string& id,
                                                   const std::string& token) const {
  if (id.empty()) {
    throw ServiceError(ErrorCode::kInvalidArgument,
                       "no session id: send it in the x-conav-session metadata");
  }
  std::shared_ptr<Session> s = find(id);
  if (token.empty() || !s->token_matches(token)) {
    throw ServiceError(ErrorCode::kUnauthenticated,
                       "wrong or missing token for session '" + id +
                           "': send CreateSession's token in the x-conav-token metadata");
  }
  return s;
}

std::vector<std::shared_ptr<Session>> SessionManager::list() const {
  const std::lock_guard lock(mutex_);
  std::vector<std::shared_ptr<Session>> out;
  for (const auto& [id, s] : sessions_) out.push_back(s);
  return out;
}

void SessionManager::close(const std::string& id, const std::string& token) {
  std::shared_ptr<Session> s = authorize(id, token);
  s->close();
  const std::lock_guard lock(mutex_);
  sessions_.erase(id);
}

void SessionManager::shutdown() {
  cache_.cancel();
  const std::lock_guard lock(mutex_);
  shutting_down_ = true;
  for (const auto& [id, s] : sessions_) s->close();
}

}  // namespace conav::session
