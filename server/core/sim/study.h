#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "server/core/sim/trial.h"

namespace conav::sim {

struct StudyOptions {
  guidance::GuidanceMode mode = guidance::GuidanceMode::kClfCbf;
  ScenarioKind scenario = ScenarioKind::kRandom;
  PilotKind pilot = PilotKind::kAgreeable;
  std::size_t trials = 50;
  std::uint64_t seed = 1;
  unsigned threads = 1;
  std::string building_name;  ///< For reports: the building's file (params.building), if any.
};

/// The study's totals over its trials.
struct StudySummary {
  std::size_t trials = 0;
  std::size_t reached_goal = 0;
  std::size_t collisions = 0;
  std::size_t timeouts = 0;
  double mean_time_to_goal_s = 0.0;  ///< Over the trials that reached the goal.
  double min_clearance_m = 0.0;      ///< The smallest of any trial.
  std::size_t path_switches = 0;     ///< Summed over the trials.
  double mean_force_n = 0.0;         ///< Mean of the trials' mean |F|.
  std::size_t shielded_steps = 0;    ///< Summed over the trials (with the shield on).
  double wall_time_s = 0.0;
};

struct StudyResult {
  StudySummary summary;
  std::vector<TrialResult> trials;  ///< In trial order, without traces.
};

/// The seed of trial `index` of a study seeded `study_seed`.
std::uint64_t trial_seed(std::uint64_t study_seed, std::size_t index);

/// Runs options.trials trials on options.threads threads. Trial i's environment and result
/// depend only on (options, params, i): the same seed gives the same results whatever the
/// number of threads. `progress(done)` is called after each trial (from worker threads, one
/// at a time).
/// @throws std::invalid_argument for invalid params or zero threads.
StudyResult run_study(const StudyOptions& options, const StudyParams& params,
                      const std::function<void(std::size_t)>& progress = {});

/// Totals of a set of trial results.
StudySummary summarize(const std::vector<TrialResult>& trials);

}  // namespace conav::sim
