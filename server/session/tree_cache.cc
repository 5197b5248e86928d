#include "server/session/tree_cache.h"

#include <iomanip>
#include <sstream>

#include "server/core/planning/plan_tree.h"
#include "server/core/planning/planner_fields.h"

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

void TreeCache::acquire(const std::string& key, const geometry::Scenario& scenario,
                        const planning::PlannerParams& params, Callback done) {
  std::shared_ptr<const TreeOutcome> ready;
  {
    const std::lock_guard lock(mutex_);
    auto it = entries_.find(key);
    if (it != entries_.end()) {
      if (!it->second.outcome) {
        it->second.waiting.push_back(std::move(done));
        return;
      }
      ready = it->second.outcome;
    } else {
      entries_[key].waiting.push_back(std::move(done));
    }
  }
  if (ready) {
    done(ready, true);
    return;
  }
  pool_.submit([this, key, scenario, params] {
    auto outcome = std::make_shared<TreeOutcome>();
    try {
      const planning::PlanResult r = planning::plan_tree(scenario, params, &cancel_);
      outcome->tree = r.tree;
      outcome->plan_time_s = r.plan_time_s;
      outcome->solved = r.status == planning::PlanStatus::kSolved;
      if (!outcome->solved) {
        outcome->failure = "the planner could not connect the start to the goal in " +
                           std::to_string(params.max_time_s) + " s";
      }
    } catch (const std::exception& e) {
      outcome->failure = e.what();
    }
    if (observer_) observer_(outcome->plan_time_s, outcome->solved);
    finish(key, std::move(outcome));
  });
}

void TreeCache::finish(const std::string& key, std::shared_ptr<const TreeOutcome> outcome) {
  std::vector<Callback> waiting;
  {
    const std::lock_guard lock(mutex_);
    Entry& e = entries_[key];
    waiting.swap(e.waiting);
    if (outcome->solved) {
      e.outcome = outcome;
    } else {
      entries_.erase(key);
    }
  }
  for (std::size_t i = 0; i < waiting.size(); ++i) waiting[i](outcome, i > 0);
}

std::size_t TreeCache::size() const {
  const std::lock_guard lock(mutex_);
  return entries_.size();
}

}  // namespace conav::session
