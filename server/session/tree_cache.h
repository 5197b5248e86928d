#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "server/core/geometry/scenario.h"
#include "server/core/planning/planned_tree.h"
#include "server/core/planning/planner_params.h"
#include "server/session/planner_pool.h"

namespace conav::session {

/// The outcome of growing one tree, shared by every session that uses it.
struct TreeOutcome {
  std::shared_ptr<const planning::PlannedTree> tree;  ///< Null when planning threw.
  bool solved = false;
  double plan_time_s = 0.0;
  std::string failure;  ///< Why it is not solved, for people.
};

/// Trees by (map, goal, planner parameters): a tree rooted at a goal serves every start on
/// the same map, so sessions that agree on those share one tree, planned once on the pool.
/// Bounded: ready trees are kept least recently used first out while their bytes exceed the
/// budget, except trees a session still holds (pinned: dropping them would free nothing).
/// A plan whose every waiting session has left is cancelled. Failed plans are not kept (a
/// later session may try again). Thread-safe.
class TreeCache {
 public:
  /// The outcome, and whether another session asked for the same tree first (it is shared).
  using Callback = std::function<void(std::shared_ptr<const TreeOutcome>, bool shared)>;
  /// Told the wall time and outcome of every plan, from the pool thread that ran it.
  using PlanObserver = std::function<void(double plan_time_s, bool solved)>;
  /// Names one wait for a tree, to give it up.
  using Ticket = std::uint64_t;

  TreeCache(PlannerPool& pool, std::size_t budget_bytes) : pool_(pool), budget_(budget_bytes) {}
  /// Set before the first acquire().
  void set_observer(PlanObserver observer) { observer_ = std::move(observer); }

  /// The cache key for a map id, goal and planner parameters.
  static std::string key(const std::string& map_id, const geometry::Pose2& goal,
                         const planning::PlannerParams& params);

  /// Calls `done` once with the tree for `key`: at once, on this thread, when it is ready;
  /// otherwise from the pool thread that plans it (growing toward `scenario.start`, queued as
  /// `owner`'s). @throws ServiceError(kResourceExhausted) when the planner queue is full.
  Ticket acquire(const std::string& key, const geometry::Scenario& scenario,
                 const planning::PlannerParams& params, const std::string& owner, Callback done);
  /// The wait `ticket` is given up (its session closed): `done` will not be called for it,
  /// and when no wait is left the plan is cancelled. Nothing when the tree came already.
  void cancel_wait(const std::string& key, Ticket ticket);

  struct Usage {
    std::size_t trees = 0;     ///< Ready trees held.
    std::size_t bytes = 0;     ///< Their memory.
    std::size_t planning = 0;  ///< Plans queued or running.
  };
  Usage usage() const;
  /// Drops ready trees over the budget that no session holds any more, and returns their
  /// bytes. A session lets go of its tree when it closes, which the cache does not see: a
  /// flood of sessions that closes leaves its trees here until this runs (housekeeping).
  std::size_t trim();
  /// Makes plans under way stop at once (at shutdown); they finish as failures.
  void cancel();

 private:
  struct Entry {
    std::shared_ptr<const TreeOutcome> outcome;        ///< Null while planning.
    std::vector<std::pair<Ticket, Callback>> waiting;  ///< The first started the plan.
    std::shared_ptr<std::atomic<bool>> cancel;         ///< This plan's own stop.
    std::uint64_t last_used = 0;
    std::size_t bytes = 0;
  };
  void finish(const std::string& key, std::shared_ptr<const TreeOutcome> outcome);
  // Requires mutex_; returns the bytes dropped, whose trees go to `dropped` (to be freed
  // after the lock: freeing hundreds of MB takes a while).
  std::size_t evict_over_budget(std::vector<std::shared_ptr<const TreeOutcome>>& dropped);

  PlannerPool& pool_;
  const std::size_t budget_;
  PlanObserver observer_;
  std::atomic<bool> cancel_all_{false};
  mutable std::mutex mutex_;
  std::map<std::string, Entry> entries_;
  Ticket next_ticket_ = 1;
  std::uint64_t tick_ = 0;
};

}  // namespace conav::session
