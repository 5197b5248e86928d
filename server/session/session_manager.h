#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "server/core/guidance/guidance_params.h"
#include "server/core/planning/planner_params.h"
#include "server/session/api_keys.h"
#include "server/session/clock.h"
#include "server/session/lease_keeper.h"
#include "server/session/map_store.h"
#include "server/session/planner_pool.h"
#include "server/session/session.h"
#include "server/session/session_store.h"
#include "server/session/store_writer.h"
#include "server/session/tree_cache.h"

namespace conav::session {

/// The server's settings that sessions inherit; checked once in the constructor.
struct ServerParams {
  planning::PlannerParams planner;
  guidance::GuidanceParams guidance;
  unsigned planner_threads = 1;
  /// How the planner pool's threads run (normal|batch|idle, ThreadPriority), and the other
  /// threads that are not streams (recorder, store writer, operator page, metrics): guidance
  /// first.
  std::string planner_priority = "idle";
  std::string background_priority = "batch";
  /// Silence since the last command's arrival after which the robot gets zero twist; also
  /// how late past its stream's fastest a command may arrive and still drive (Session::guide).
  double pilot_timeout_s = 0.2;
  double robot_timeout_s = 0.5;   ///< A robot that streamed, then fell silent this long, is lost.
  double max_prediction_s = 1.0;  ///< The longest look-ahead a command's predict_s gets.
  std::size_t max_sessions = 256;
  std::size_t max_tree_nodes = 50'000;  ///< Upper bound a session may ask for.
  std::size_t max_maps_per_key = 100;   ///< Uploaded maps one API key may hold.
  double session_idle_ttl_s = 3600.0;   ///< A session with no stream this long expires.
  std::size_t tree_cache_mb = 256;      ///< Ready trees kept past this are dropped, LRU first.
  std::size_t max_queued_plans = 256;   ///< Plans waiting for a planner thread.
  std::size_t max_sessions_per_key = 64;
  std::size_t max_watchers_per_session = 16;
  std::size_t max_watchers = 256;  ///< Watch streams in all.
  /// With a shared store: how long a replica's claim on a session's streams lasts unless
  /// renewed (it is renewed every third of it while it serves). (0, 60].
  double lease_s = 1.0;
  /// This server's name among replicas (x-conav-replica, the leases); empty: the host name
  /// (conav-server fills it in).
  std::string replica_name;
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
  bool record = false;  ///< Record it (see Session::Settings::record).
};

/// What a call on one session carries: the session it names, and a token (the session's or
/// its watch token) or an API key.
struct SessionCredentials {
  std::string session_id;
  std::string token;
  std::string api_key;
};

/// What a session-scoped call wants to do. kDrive (Pilot, Robot, UpdateObstacles) takes the
/// session token; kClose takes it, an admin key or the owning operator's key; kWatch (Watch,
/// GetTree, GetSession, the session's map) takes any of those or the watch token.
enum class Need { kWatch, kClose, kDrive };

/// Maps, sessions, the tree cache and the planner pool, and who may use them. Thread-safe.
class SessionManager {
 public:
  /// @throws std::invalid_argument for invalid params.
  SessionManager(const ServerParams& params, const Clock& clock, ApiKeys keys = ApiKeys::open());
  const Clock& clock() const { return clock_; }
  ~SessionManager();

  /// The caller of a server-wide call. With API keys configured: the key's owner.
  /// @throws ServiceError(kUnauthenticated) for a missing or unknown key.
  Caller caller(std::string_view api_key) const;

  struct Created {
    std::string id;
    std::string token;        ///< Drives the session; the server keeps only its hash.
    std::string watch_token;  ///< Observes it, read-only.
    std::shared_ptr<Session> session;
  };
  /// Validates the request, creates the session (owned by `caller`) and starts (or joins)
  /// its tree's planning.
  /// @throws ServiceError: kNotFound (map), kInvalidArgument (poses, parameters, collisions),
  ///   kResourceExhausted (too many sessions), kUnavailable (shutting down).
  Created create(const SessionRequest& request, const Caller& caller = kOpenCaller);

  /// The session to attach a drive stream (pilot, robot) to. With a shared store this replica
  /// must hold the session's lease: it takes it (and the session's newest record, when
  /// another replica wrote it last), or renews its own; it keeps it while any drive stream is
  /// attached (release()). Returns the session to use (a fresher copy, maybe).
  /// @throws ServiceError(kUnavailable) while another replica's lease runs;
  ///   (kNotFound) when another replica closed it meanwhile.
  std::shared_ptr<Session> claim(const std::shared_ptr<Session>& session);
  /// A drive stream of the session ended: the lease is given up once none is left.
  void release(const Session& session);
  /// This server's replica name.
  const std::string& replica_name() const { return params_.replica_name; }

  /// The session the credentials name, if they allow `need`.
  /// @throws ServiceError: kInvalidArgument (no session named), kNotFound, kUnauthenticated
  ///   (no credential, or a wrong one: another session's token is a wrong token),
  ///   kPermissionDenied (a valid credential that does not allow `need`).
  std::shared_ptr<Session> authorize(const SessionCredentials& credentials, Need need) const;
  /// The sessions `caller` may see: every one for an admin, its own for an operator.
  std::vector<std::shared_ptr<Session>> list(const Caller& caller) const;
  /// What ListSessions shows: list()'s sessions, and with a shared store also those other
  /// replicas serve, as the store last had them.
  std::vector<SessionInfo> list_info(const Caller& caller) const;
  /// A session by id, with no credential check: for the server itself and its tests. With a
  /// shared store, one this replica does not hold is loaded from the store.
  /// @throws ServiceError(kNotFound); (kUnavailable) when the store cannot be read.
  std::shared_ptr<Session> find(const std::string& id) const;
  /// Every session (for the server itself: metrics, shutdown).
  std::vector<std::shared_ptr<Session>> all() const;
  /// Closes the session the credentials may close, and returns it (its streams are to end).
  /// @throws as authorize(credentials, Need::kClose).
  std::shared_ptr<Session> close(const SessionCredentials& credentials);

  /// The settings new sessions start from.
  const ServerParams& params() const { return params_; }
  MapStore& maps() { return maps_; }
  /// Told about every plan (for metrics); set before the first create().
  void set_plan_observer(TreeCache::PlanObserver observer) {
    cache_.set_observer(std::move(observer));
  }
  /// What the server holds now, for its gauges.
  struct Usage {
    std::size_t sessions = 0;
    std::size_t watchers = 0;
    std::size_t maps = 0;  ///< Uploaded.
    TreeCache::Usage trees;
    std::size_t planning_queue = 0;
  };
  Usage usage() const;
  /// Drops cached trees over tree_cache_mb that closed sessions let go of; returns their
  /// bytes (TreeCache::trim). Once a second, from housekeeping.
  std::size_t trim_trees() { return cache_.trim(); }
  /// Closes and forgets every session that has had no stream attached for
  /// session_idle_ttl_s; returns them (their streams, watchers' included, are to be ended).
  /// With a store they are deleted from it; with a shared store only once the store's record
  /// has been idle that long and no replica leases the session (checked once a minute).
  std::vector<std::shared_ptr<Session>> expire_idle();
  /// Refuses new sessions from now on and closes every session. With a store, writes what
  /// changed first, and keeps the sessions there (a restarted server takes them up again).
  void shutdown();

  /// What use_store() took up.
  struct Restored {
    std::size_t sessions = 0;
    std::size_t maps = 0;
    std::size_t expired = 0;           ///< Idle past session_idle_ttl_s: deleted from the store.
    std::vector<std::string> skipped;  ///< "ID: why", for records that could not be used.
  };
  /// At start, before serving: takes up the store's maps and sessions (each session waits for
  /// its tree again, regrown from its record, with its robot held at zero twist until then),
  /// deletes those idle past session_idle_ttl_s (downtime counts), then writes every change
  /// through to the store from a StoreWriter thread, `period` apart. The store must outlive
  /// this manager. @throws StoreError when the store cannot be read.
  Restored use_store(SessionStore& store, StoreWriter::Reporter report,
                     std::chrono::milliseconds period = std::chrono::milliseconds(100));
  /// The store writer's figures (for metrics); nothing without a store.
  std::optional<StoreWriter::Stats> store_stats() const;
  /// This replica's leases (a shared store only).
  std::optional<LeaseKeeper::Stats> lease_stats() const;
  /// Writes what changed to the store now; true without a store.
  bool flush_store();

 private:
  /// Gives up a closed session's wait for its tree (cancelling a plan nobody else wants).
  void release_plan(const Session& s);
  /// Starts (or joins) the plan of `session`'s tree, grown toward `tree_start`.
  /// @throws ServiceError(kResourceExhausted) when the planner queue is full.
  void start_plan(const std::shared_ptr<Session>& session, const geometry::Pose2& tree_start,
                  const std::string& owner);
  /// Builds one stored session again, idle `idle_s` already. @throws std::invalid_argument.
  void restore(const SessionRecord& record, double idle_s);
  /// The settings every session takes from the server.
  Session::Settings session_settings(const SessionRequest& request) const;

  ServerParams params_;
  ApiKeys keys_;
  const Clock& clock_;
  MapStore maps_;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Session>> sessions_;
  /// Each session's wait for its tree, by session id, until the tree comes.
  std::map<std::string, std::pair<std::string, TreeCache::Ticket>> waits_;
  bool shutting_down_ = false;
  PlannerPool pool_;
  TreeCache cache_;  ///< Uses pool_; the destructor stops pool_ before either is destroyed.
  SessionStore* store_ = nullptr;
  /// This replica's leases (shared store only).
  std::unique_ptr<LeaseKeeper> leases_;
  std::mutex claim_mutex_;  ///< Taken before mutex_ when both are.
  /// A session whose lease was lost: forgotten here, its streams ended.
  void hand_over(const std::string& id);
  /// Sessions the writer writes: all of them, or with a shared store those leased here whose
  /// lease's deadline has not passed.
  std::vector<std::shared_ptr<Session>> writable() const;
  std::chrono::steady_clock::time_point last_sweep_{};
  /// Deletes stored sessions idle past the TTL that no replica serves (shared store).
  void sweep_store();
  std::unique_ptr<StoreWriter> writer_;  ///< Reads sessions_: the destructor ends it first.
};

}  // namespace conav::session
