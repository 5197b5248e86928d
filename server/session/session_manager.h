#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "server/core/guidance/guidance_params.h"
#include "server/core/planning/planner_params.h"
#include "server/session/clock.h"
#include "server/session/map_store.h"
#include "server/session/planner_pool.h"
#include "server/session/session.h"
#include "server/session/tree_cache.h"

namespace conav::session {

/// The server's settings that sessions inherit; checked once in the constructor.
struct ServerParams {
  planning::PlannerParams planner;
  guidance::GuidanceParams guidance;
  unsigned planner_threads = 1;
  double pilot_timeout_s = 0.2;
  std::size_t max_sessions = 256;
  std::size_t max_tree_nodes = 50'000;  ///< Upper bound a session may ask for.
};

/// @throws std::invalid_argument naming the first value out of range.
void validate(const ServerParams& params);

/// A new session: where, and with which parameters (the server's, with whatever the client
/// overrode already applied; create() checks them).
struct SessionRequest {
  std::string map_id;
  geometry::Pose2 start;
  geometry::Pose2 goal;
  planning::PlannerParams planner;
  guidance::GuidanceParams guidance;
};

/// Maps, sessions, the tree cache and the planner pool. Thread-safe.
class SessionManager {
 public:
  /// @throws std::invalid_argument for invalid params.
  SessionManager(const ServerParams& params, const Clock& clock);
  ~SessionManager();

  struct Created {
    std::string id;
    std::string token;
    std::shared_ptr<Session> session;
  };
  /// Validates the request, creates the session and starts (or joins) its tree's planning.
  /// @throws ServiceError: kNotFound (map), kInvalidArgument (poses, parameters, collisions),
  ///   kResourceExhausted (too many sessions), kUnavailable (shutting down).
  Created create(const SessionRequest& request);

  /// @throws ServiceError(kNotFound).
  std::shared_ptr<Session> find(const std::string& id) const;
  /// @throws ServiceError(kNotFound) or (kUnauthenticated) for a missing or wrong token.
  std::shared_ptr<Session> authorize(const std::string& id, const std::string& token) const;
  std::vector<std::shared_ptr<Session>> list() const;
  /// @throws as authorize().
  void close(const std::string& id, const std::string& token);

  /// The settings new sessions start from.
  const ServerParams& params() const { return params_; }
  MapStore& maps() { return maps_; }
  /// Told about every plan (for metrics); set before the first create().
  void set_plan_observer(TreeCache::PlanObserver observer) {
    cache_.set_observer(std::move(observer));
  }
  std::size_t trees() const { return cache_.size(); }
  std::size_t planning_queue() const { return pool_.queued(); }
  /// Refuses new sessions from now on and closes every session.
  void shutdown();

 private:
  std::string random_hex(std::size_t bytes);

  ServerParams params_;
  const Clock& clock_;
  MapStore maps_;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Session>> sessions_;
  std::uint64_t next_id_ = 1;
  bool shutting_down_ = false;
  std::mt19937_64 rng_;
  PlannerPool pool_;
  TreeCache cache_;  ///< Uses pool_; the destructor stops pool_ before either is destroyed.
};

}  // namespace conav::session
