#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "server/core/common/windowed_min.h"
#include "server/core/geometry/scenario.h"
#include "server/core/guidance/grid_obstacles.h"
#include "server/core/guidance/guidance.h"
#include "server/core/guidance/shield.h"
#include "server/core/planning/planner_params.h"
#include "server/session/clock.h"
#include "server/session/credentials.h"
#include "server/session/event_log.h"
#include "server/session/force_limit.h"
#include "server/session/lease_deadline.h"
#include "server/session/session_record.h"
#include "server/session/tree_cache.h"

namespace conav::session {

/// A session as observers see it.
struct SessionInfo {
  std::string id;
  std::string map_id;
  SessionState state = SessionState::kPlanning;
  geometry::Pose2 start;
  geometry::Pose2 goal;
  geometry::Pose2 robot_pose;
  std::size_t tree_nodes = 0;
  planning::NodeId path_id = planning::kNoNode;
  double plan_time_s = 0.0;
  /// The session clock's time (s) when the guidance went live in this process; 0 before.
  double ready_stamp_s = 0.0;
  bool shared_tree = false;
  std::string failure;
  bool pilot_connected = false;
  bool robot_connected = false;
  std::size_t watchers = 0;
};

/// The pilot's command, already validated at the edge: a planar velocity, or a unicycle
/// command that enters the guidance as speed [cos theta, sin theta] at the robot's heading.
struct PilotInput {
  std::uint64_t seq = 0;
  /// When the pilot sent it, on the pilot's own clock (s); 0 for an unstamped command. Only
  /// differences between a stream's stamps are used (no synchronised clocks needed).
  double stamp_s = 0.0;
  /// Compute the set-point for the robot's pose this far ahead (s): a far station's round
  /// trip, after which its pilot's answer to this reply reaches the robot. 0: the pose now.
  double predict_s = 0.0;
  bool planar = false;
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();
  double speed_mps = 0.0;
  double yaw_rate_radps = 0.0;
};

struct PilotResult {
  bool planning = false;         ///< No tree yet (or planning failed): no guidance, zero force.
  guidance::GuidanceOutput out;  ///< Bounded for the wire (see bound_force).
  bool force_limited = false;    ///< A force was scaled down to guidance.max_force_n.
  bool output_invalid = false;   ///< A non-finite output was zeroed.
  /// The robot had streamed its state and has been silent past robot_timeout_s: the guidance
  /// would act on a pose that is no longer true, so the force is zero.
  bool robot_lost = false;
  /// The command came later than pilot_timeout_s past the fastest of its stream's recent
  /// commands (see Session::guide): answered, but never driven.
  bool late = false;
  double lag_s = 0.0;  ///< How much later than that fastest command it came (s).
  /// What a station needs to render the force itself (F of guidance::force_at); no_force when
  /// this reply's force is zero whatever the command (planning, at goal, robot lost, ...).
  guidance::ForceSetpoint setpoint;
  double server_stamp_s = 0.0;     ///< The session clock when the step ran (s).
  double robot_state_age_s = 0.0;  ///< How old the robot state behind the step was; 0 before any.
  double predicted_s = 0.0;        ///< How far ahead of that state the step's pose was predicted.
};

/// The robot's state, validated at the edge.
struct RobotInput {
  geometry::Pose2 pose;
  double speed_mps = 0.0;
  double yaw_rate_radps = 0.0;
  std::uint64_t relocalizations = 0;  ///< The robot's count of localization jumps.
};

/// What the robot is told to do: the pilot's latest command, or nothing once the pilot has
/// been silent past the timeout.
struct DriveResult {
  double speed_mps = 0.0;
  double yaw_rate_radps = 0.0;
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();  ///< For point-robot simulators.
  bool pilot_stale = true;
  std::uint64_t pilot_seq = 0;  ///< The pilot command it carries (when not stale).
  double pilot_stamp_s = 0.0;   ///< That command's stamp, on the pilot's clock.
  bool shielded = false;        ///< The safety shield changed the pilot's command into this.
  /// Zero twist because this replica cannot vouch for the guidance: a session restored from
  /// the store waits for its tree again (the pilot's command is never driven without the
  /// guidance it had), or this replica's lease on it ran out without a renewal.
  bool held = false;
};

struct Snapshot {
  SessionInfo info;
  double stamp_s = 0.0;  ///< The session clock when it was taken (s).
  Eigen::Vector2d force_n = Eigen::Vector2d::Zero();
  Eigen::Vector2d u_ref_mps = Eigen::Vector2d::Zero();
  Eigen::Vector2d u_clf_mps = Eigen::Vector2d::Zero();
  Eigen::Vector2d u_cbf_mps = Eigen::Vector2d::Zero();
  Eigen::Vector2d temp_goal_m = Eigen::Vector2d::Zero();
  double speed_mps = 0.0;  ///< As the robot last reported it.
  /// From the robot's centre to the nearest obstacle's edge (map, its grid, dynamic and
  /// sensed), m.
  double clearance_m = 0.0;
  /// The station's own measure of its round trip, as its last command carried it (predict_s);
  /// 0 for a station that does not send it.
  double pilot_round_trip_s = 0.0;
  std::vector<std::pair<std::uint32_t, guidance::MovingCircle>> obstacles;
  std::vector<std::pair<std::uint32_t, guidance::MovingCircle>> sensed;  ///< Unexpired only.
  std::vector<SessionEvent> events;  ///< Those after the caller's cursor (see snapshot()).
};

/// One robot, one pilot, any observers. Holds the guidance (Algorithm 1) over a shared tree
/// once it is ready; every call is thread-safe (one mutex, held for a guidance step at most:
/// planning happens elsewhere and only hands the finished tree over).
class Session {
 public:
  struct Settings {
    guidance::GuidanceParams guidance;
    planning::PlannerParams planner;
    /// Silence since the last command's arrival after which the robot gets zero twist; also
    /// the most a command may lag its stream's fastest recent one and still be driven.
    double pilot_timeout_s = 0.2;
    double robot_timeout_s = 0.5;   ///< A robot silent this long (after streaming) is lost.
    double heading_gain_1ps = 2.0;  ///< Planar command -> yaw rate: gain on the heading error.
    /// The longest look-ahead a pilot command may ask for (PilotInput::predict_s, plus the
    /// robot state's age): past it the prediction is worth less than the pose.
    double max_prediction_s = 1.0;
    /// The sensed set (set_sensed_obstacles) is dropped this long after its last update.
    double sensed_obstacle_ttl_s = 0.5;
    /// Recorded to an MCAP file whatever the server's recording.all_sessions says (when the
    /// server records at all: recording.dir).
    bool record = false;
  };

  /// What a token lets its holder do with this session.
  enum class Access { kNone, kWatch, kDrive };

  /// `token` and `watch_token` are kept only as hashes; `owner` is the API key's name that
  /// created it.
  Session(std::string id, std::string_view token, std::string_view watch_token, std::string owner,
          std::string map_id, geometry::Scenario scenario, Settings settings, const Clock& clock);
  /// A session taken from a store's record: its hashes, state, path, robot pose and dynamic
  /// obstacles, waiting for its tree (on_tree) with the robot held; `settings` are the
  /// server's now, with the record's planner and guidance parameters; idle for `idle_s`
  /// already (the time it spent idle before, downtime included).
  /// @throws std::invalid_argument for a record whose hashes are not hex SHA-256.
  Session(const SessionRecord& record, Settings settings, const Clock& clock, double idle_s = 0.0);

  const std::string& id() const { return id_; }
  /// kDrive for the session token, kWatch for the watch token, else kNone; constant time.
  Access access(std::string_view token) const;
  const std::string& owner() const { return owner_; }
  const std::string& map_id() const { return map_id_; }
  const geometry::Scenario& scenario() const { return scenario_; }
  const Settings& settings() const { return settings_; }
  /// Its tree came (solved or not).
  bool has_tree() const;
  /// The start the session's tree is grown toward: its own, or (once a shared tree came)
  /// that tree's.
  geometry::Pose2 tree_start() const;

  /// Counts the changes a store keeps (state, path, robot pose, obstacles, streams attached):
  /// the store writer writes a session again when this moved. Lock-free.
  std::uint64_t version() const { return version_.load(std::memory_order_acquire); }
  /// What a store keeps of the session now; `now_unix_s` dates it.
  SessionRecord record(double now_unix_s) const;

  /// Hands the planned tree over (from the planner pool, or at once for a cached tree).
  /// Everything the guidance needs is allocated here, sized for every obstacle it will see.
  void on_tree(const std::shared_ptr<const TreeOutcome>& outcome, bool shared);

  SessionInfo info() const;
  /// One guidance step (Algorithm 1). Allocates nothing and never throws. A command is late
  /// when its one-way delay (arrival minus stamp, which carries the clocks' offset) exceeds
  /// the smallest of its stream's last 10-20 s by more than pilot_timeout_s: it was held up in
  /// the link (a cut, a queue) and is answered but never driven, so the robot never executes
  /// a command from before a cut once the link is back.
  PilotResult guide(const PilotInput& input);
  DriveResult drive(const RobotInput& input);
  /// Replaces the dynamic obstacles (and grows the CBF's buffers to fit, here, not in guide()).
  /// Both this and set_sensed_obstacles() offer a path around those that block the suggested
  /// path (reroute_around_unknown).
  void set_obstacles(std::vector<std::pair<std::uint32_t, guidance::MovingCircle>> obstacles);
  /// Replaces the sensed set (the robot's own sensors), never the obstacles of set_obstacles():
  /// circles whose centre lies within a map obstacle grown by kMapMatchM are the map's own
  /// (the planner and the CBF have them already) and are dropped. The set expires
  /// sensed_obstacle_ttl_s after this call. Returns how many were dropped.
  std::size_t set_sensed_obstacles(
      std::vector<std::pair<std::uint32_t, guidance::MovingCircle>> obstacles);
  static constexpr double kMapMatchM = 0.1;
  /// The session now, with the events numbered `*event_cursor` on (the cursor moves past
  /// them: each observer keeps its own); none without a cursor.
  Snapshot snapshot(std::uint64_t* event_cursor = nullptr);
  /// A pilot command was rejected at the edge (malformed, out of range): one kRejected event
  /// for a run of them (the next usable command ends the run).
  void note_rejected();
  /// The tree and the current path (empty while planning).
  std::shared_ptr<const planning::PlannedTree> tree() const;
  std::vector<geometry::Pose2> current_path() const;

  /// One pilot stream and one robot stream at a time; false when one is attached already.
  bool attach_pilot();
  void detach_pilot();
  bool attach_robot();
  void detach_robot();
  /// False (and nothing added) when it has `limit` watchers already.
  bool add_watcher(std::size_t limit);
  void remove_watcher();
  /// Since when no stream (pilot, robot or watcher) has been attached; nothing while one is.
  std::optional<TimePoint> idle_since() const;

  void close();
  bool closed() const;
  /// Closes it here because another replica serves it now (this one lost its lease): its
  /// streams end, and the store keeps it.
  void hand_over();
  bool handed_over() const;
  /// Under a shared store: the lease this replica drives it under. From then on drive()
  /// gives zero twist (held) whenever the deadline has passed; without one it drives as a
  /// single server does.
  void set_lease(std::shared_ptr<const LeaseDeadline> lease);
  /// Whether it may be driven (and written) now: no lease set, or the lease holds.
  bool lease_holds(TimePoint now) const;
  /// The written_unix_s of the record it was built from (0: made here, by create()).
  double restored_from_unix_s() const { return restored_from_unix_s_; }

 private:
  void rebuild_obstacles();  // Requires mutex_.
  /// The grid's blocking cells within guidance.grid_range_m of `at`, at most
  /// guidance.grid_max_constraints, as circles after grid_first_ (no allocation). Requires mutex_.
  void add_grid_obstacles(const Eigen::Vector2d& at);
  /// What the CBF's buffers must hold: every obstacle and the grid's cells.
  std::size_t cbf_slots() const { return grid_first_ + (grid_ ? grid_->max_cells() : 0); }
  /// A path around the obstacles the planner did not know (dynamic and sensed), when they block
  /// the suggested one ahead of the robot (Guidance::reroute); a new-path event when it
  /// changes. Requires mutex_.
  void reroute_around_unknown();
  /// Drops the sensed set once it is older than sensed_obstacle_ttl_s. Requires mutex_.
  void expire_sensed(TimePoint now);
  void note_detached();  // Requires mutex_.
  void changed() { version_.fetch_add(1, std::memory_order_acq_rel); }
  void event(SessionEvent::Kind kind, planning::NodeId path = planning::kNoNode);  // mutex_.

  const std::string id_;
  std::atomic<std::uint64_t> version_{1};
  const SecretHash token_hash_;
  const SecretHash watch_hash_;
  const std::string owner_;
  const std::string map_id_;
  const geometry::Scenario scenario_;
  const Settings settings_;
  /// The CBF model's set-point constants, for turning a unicycle command into u_ref (the
  /// heading is each command's).
  guidance::ForceSetpoint command_model_ = guidance::setpoint_of(settings_.guidance, {}, 0.0);
  const Clock& clock_;

  mutable std::mutex mutex_;
  SessionState state_ = SessionState::kPlanning;
  std::shared_ptr<const TreeOutcome> outcome_;
  std::optional<guidance::Guidance> guidance_;
  std::optional<guidance::Shield> shield_;  ///< With guidance.shield only.
  std::vector<std::pair<std::uint32_t, guidance::MovingCircle>> sensed_;
  TimePoint sensed_at_{};
  bool shared_tree_ = false;
  geometry::Pose2 tree_start_;
  /// Restored: the path to take again once the tree comes, and the robot held until then.
  SessionState restored_state_ = SessionState::kPlanning;
  planning::NodeId restored_path_ = planning::kNoNode;
  bool held_ = false;
  std::shared_ptr<const LeaseDeadline> lease_;
  std::optional<TimePoint> ready_at_;  ///< When the guidance went live in this process.
  std::string failure_;
  std::vector<std::pair<std::uint32_t, guidance::MovingCircle>> dynamic_;
  /// The map's circles, the dynamic ones, the sensed ones, then (from grid_first_) the grid's
  /// cells near the robot, chosen again at each step (add_grid_obstacles).
  std::vector<guidance::MovingCircle> cbf_obstacles_;
  std::size_t grid_first_ = 0;
  std::optional<guidance::GridObstacles> grid_;  ///< On a grid map only.
  geometry::Pose2 robot_pose_;
  double robot_speed_mps_ = 0.0, robot_yaw_rate_radps_ = 0.0;  ///< As the robot reported.
  std::optional<TimePoint> last_pilot_;         ///< The last driven command's arrival.
  std::optional<TimePoint> pilot_attached_at_;  ///< When the pilot stream now attached came.
  WindowedMin<double> pilot_delay_{10.0};       ///< arrival - stamp, this pilot stream's.
  std::optional<TimePoint> last_robot_;
  /// The robot stream's count of localization jumps (unset until its first state).
  std::optional<std::uint64_t> relocalizations_;
  PilotInput last_command_;
  Eigen::Vector2d last_u_ref_ = Eigen::Vector2d::Zero();
  guidance::GuidanceOutput last_output_;
  EventLog events_;
  bool rejecting_ = false;      ///< In a run of rejected commands (one event per run).
  bool qp_infeasible_ = false;  ///< The last step's QP had no solution.
  bool pilot_stale_ = false;    ///< The last drive() found the pilot silent.
  bool pilot_attached_ = false;
  bool robot_attached_ = false;
  std::size_t watchers_ = 0;
  TimePoint idle_since_;  ///< Valid while nothing is attached.
  bool closed_ = false;
  bool handed_over_ = false;
  const double restored_from_unix_s_ = 0.0;
};

}  // namespace conav::session
