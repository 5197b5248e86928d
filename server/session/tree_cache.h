#pragma once

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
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
/// Failed plans are not kept (a later session may try again). Thread-safe.
class TreeCache {
 public:
  /// The outcome, and whether another session asked for the same tree first (it is shared).
  using Callback = std::function<void(std::shared_ptr<const TreeOutcome>, bool shared)>;

  /// Told the wall time and outcome of every plan, from the pool thread that ran it.
  using PlanObserver = std::function<void(double plan_time_s, bool solved)>;

  explicit TreeCache(PlannerPool& pool) : pool_(pool) {}
  /// Set before the first acquire().
  void set_observer(PlanObserver observer) { observer_ = std::move(observer); }

  /// The cache key for a map id, goal and planner parameters.
  static std::string key(const std::string& map_id, const geometry::Pose2& goal,
                         const planning::PlannerParams& params);

  /// Calls `done` once with the tree for `key`: at once, on this thread, when it is ready;
  /// otherwise from the pool thread that plans it (growing toward `scenario.start`).
  void acquire(const std::string& key, const geometry::Scenario& scenario,
               const planning::PlannerParams& params, Callback done);

  /// Trees held (ready or planning).
  std::size_t size() const;
  /// Makes plans under way stop at once (at shutdown); they finish as failures.
  void cancel() { cancel_ = true; }

 private:
  struct Entry {
    std::shared_ptr<const TreeOutcome> outcome;  ///< Null while planning.
    std::vector<Callback> waiting;  ///< The first is the session that started the plan.
  };
  void finish(const std::string& key, std::shared_ptr<const TreeOutcome> outcome);

  PlannerPool& pool_;
  PlanObserver observer_;
  std::atomic<bool> cancel_{false};
  mutable std::mutex mutex_;
  std::map<std::string, Entry> entries_;
};

}  // namespace conav::session
