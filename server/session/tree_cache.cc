#include "server/session/tree_cache.h"

#include <iomanip>
#include <sstream>

#include "server/core/planning/plan_tree.h"
#include "server/core/planning/planner_fields.h"
#include "server/session/service_error.h"

namespace conav::session {

std::string TreeCache::key(const std::string& map_id, const geometry::Pose2& goal,
                           const planning::PlannerParams& params) {
  std::ostringstream k;
  k << std::setprecision(17) << map_id << '|' << goal.x << ',' << goal.y << ',' << goal.theta;
  planning::visit_planner_params(params, [&](const char* name, const auto& v) {
    if (std::string_view(name) != "max_time_s") k << '|' << name << '=' << v;
  });
  return k.str();
}

TreeCache::Ticket TreeCache::acquire(const std::string& key, const geometry::Scenario& scenario,
                                     const planning::PlannerParams& params,
                                     const std::string& owner, Callback done) {
  std::shared_ptr<const TreeOutcome> ready;
  std::shared_ptr<std::atomic<bool>> cancel;
  Ticket ticket = 0;
  {
    const std::lock_guard lock(mutex_);
    ticket = next_ticket_++;
    auto it = entries_.find(key);
    if (it != entries_.end()) {
      it->second.last_used = ++tick_;
      if (!it->second.outcome) {
        it->second.waiting.emplace_back(ticket, std::move(done));
        return ticket;
      }
      ready = it->second.outcome;
    } else {
      Entry& e = entries_[key];
      e.waiting.emplace_back(ticket, std::move(done));
      e.cancel = std::make_shared<std::atomic<bool>>(cancel_all_.load());
      e.last_used = ++tick_;
      cancel = e.cancel;
    }
  }
  if (ready) {
    done(ready, true);
    return ticket;
  }
  const bool queued = pool_.submit(owner, [this, key, scenario, params, cancel] {
    auto outcome = std::make_shared<TreeOutcome>();
    try {
      const planning::PlanResult r = planning::plan_tree(scenario, params, cancel.get());
      outcome->tree = r.tree;
      outcome->plan_time_s = r.plan_time_s;
      outcome->solved = r.status == planning::PlanStatus::kSolved && !*cancel;
      if (!outcome->solved) {
        outcome->failure = *cancel ? "planning was cancelled"
                                   : "the planner could not connect the start to the goal in " +
                                         std::to_string(params.max_time_s) + " s";
      }
    } catch (const std::exception& e) {
      outcome->failure = e.what();
    }
    if (observer_) observer_(outcome->plan_time_s, outcome->solved);
    finish(key, std::move(outcome));
  });
  if (!queued) {
    const std::lock_guard lock(mutex_);
    entries_.erase(key);
    throw ServiceError(ErrorCode::kResourceExhausted,
                       "the planner queue is full; try again when plans have finished");
  }
  return ticket;
}

void TreeCache::cancel_wait(const std::string& key, Ticket ticket) {
  const std::lock_guard lock(mutex_);
  auto it = entries_.find(key);
  if (it == entries_.end() || it->second.outcome) return;
  auto& waiting = it->second.waiting;
  std::erase_if(waiting, [&](const auto& w) { return w.first == ticket; });
  if (waiting.empty()) *it->second.cancel = true;  // Nobody wants it: stop growing it.
}

void TreeCache::finish(const std::string& key, std::shared_ptr<const TreeOutcome> outcome) {
  std::vector<std::pair<Ticket, Callback>> waiting;
  std::vector<std::shared_ptr<const TreeOutcome>> dropped;  // Freed after the lock.
  {
    const std::lock_guard lock(mutex_);
    Entry& e = entries_[key];
    waiting.swap(e.waiting);
    if (outcome->solved) {
      e.outcome = outcome;
      e.bytes = outcome->tree ? outcome->tree->memory_bytes() : 0;
      e.last_used = ++tick_;
      evict_over_budget(dropped);
    } else {
      entries_.erase(key);
    }
  }
  for (std::size_t i = 0; i < waiting.size(); ++i) waiting[i].second(outcome, i > 0);
}

std::size_t TreeCache::trim() {
  std::vector<std::shared_ptr<const TreeOutcome>> dropped;  // Freed after the lock.
  const std::lock_guard lock(mutex_);
  return evict_over_budget(dropped);
}

std::size_t TreeCache::evict_over_budget(std::vector<std::shared_ptr<const TreeOutcome>>& dropped) {
  std::size_t bytes = 0;
  std::size_t dropped_bytes = 0;
  for (const auto& [k, e] : entries_) bytes += e.bytes;
  while (bytes > budget_) {
    auto oldest = entries_.end();
    for (auto it = entries_.begin(); it != entries_.end(); ++it) {
      // Held only here (a session holding it makes the count larger): evictable.
      const bool pinned = !it->second.outcome || it->second.outcome.use_count() > 1;
      if (!pinned &&
          (oldest == entries_.end() || it->second.last_used < oldest->second.last_used)) {
        oldest = it;
      }
    }
    if (oldest == entries_.end()) break;  // Everything left is in use.
    bytes -= oldest->second.bytes;
    dropped_bytes += oldest->second.bytes;
    dropped.push_back(std::move(oldest->second.outcome));
    entries_.erase(oldest);
  }
  return dropped_bytes;
}

TreeCache::Usage TreeCache::usage() const {
  const std::lock_guard lock(mutex_);
  Usage u;
  for (const auto& [k, e] : entries_) {
    if (e.outcome) {
      ++u.trees;
      u.bytes += e.bytes;
    } else {
      ++u.planning;
    }
  }
  return u;
}

void TreeCache::cancel() {
  cancel_all_ = true;
  const std::lock_guard lock(mutex_);
  for (auto& [k, e] : entries_) {
    if (e.cancel) *e.cancel = true;
  }
}

}  // namespace conav::session
