#include "server/core/sim/study.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>

#include "server/core/common/check.h"
#include "server/core/sim/seeds.h"

namespace conav::sim {

std::uint64_t trial_seed(std::uint64_t study_seed, std::size_t index) {
  return mix_seed(study_seed, index);
}

StudySummary summarize(const std::vector<TrialResult>& trials) {
  StudySummary s;
  s.trials = trials.size();
  s.min_clearance_m = std::numeric_limits<double>::infinity();
  double time_sum = 0.0, force_sum = 0.0;
  for (const TrialResult& t : trials) {
    const TrialMetrics& m = t.metrics;
    s.reached_goal += m.reached_goal ? 1 : 0;
    s.collisions += m.collided ? 1 : 0;
    s.timeouts += m.timed_out ? 1 : 0;
    if (m.reached_goal) time_sum += m.time_s;
    s.min_clearance_m = std::min(s.min_clearance_m, m.min_clearance_m);
    s.path_switches += m.path_switches;
    force_sum += m.mean_force_n;
    s.shielded_steps += m.shielded_steps.value_or(0);
  }
  s.mean_time_to_goal_s = s.reached_goal > 0 ? time_sum / static_cast<double>(s.reached_goal) : 0.0;
  s.mean_force_n = trials.empty() ? 0.0 : force_sum / static_cast<double>(trials.size());
  return s;
}

StudyResult run_study(const StudyOptions& o, const StudyParams& params,
                      const std::function<void(std::size_t)>& progress) {
  validate(params);
  CONAV_THROW_UNLESS(o.threads >= 1, "study: threads must be >= 1");
  const auto t0 = std::chrono::steady_clock::now();
  StudyResult result;
  result.trials.resize(o.trials);
  std::atomic<std::size_t> next{0};
  std::size_t done = 0;
  std::mutex mutex;  // Guards `done`, the progress callback and `failure`.
  std::exception_ptr failure;
  const auto worker = [&] {
    for (std::size_t i = next++; i < o.trials; i = next++) {
      try {
        const TrialEnvironment env = make_environment(o.scenario, trial_seed(o.seed, i), params);
        result.trials[i] = run_trial(env, o.mode, o.pilot, params);
      } catch (...) {
        const std::lock_guard lock(mutex);
        if (!failure) failure = std::current_exception();
        next = o.trials;  // Stop the others early.
        return;
      }
      const std::lock_guard lock(mutex);
      ++done;
      if (progress) progress(done);
    }
  };
  std::vector<std::thread> pool;
  const unsigned n =
      std::min<unsigned>(o.threads, static_cast<unsigned>(std::max<std::size_t>(o.trials, 1)));
  for (unsigned k = 1; k < n; ++k) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  result.summary = summarize(result.trials);
  result.summary.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace conav::sim
