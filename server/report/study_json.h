#pragma once

#include <nlohmann/json.hpp>

#include "server/core/sim/study.h"

namespace conav::report {

/// One trial's seed and metrics (a line of --trials-out).
nlohmann::json trial_json(const sim::TrialResult& trial);

/// The study's totals, with the run's settings and every constant (`params`).
nlohmann::json study_json(const sim::StudyOptions& options, const sim::StudySummary& summary,
                          const sim::StudyParams& params);

}  // namespace conav::report
