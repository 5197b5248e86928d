#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "server/core/sim/study_params.h"

namespace conav::config {

/// Parses a study file: sections arena, dynamic_obstacle, sim, planner, guidance, each a
/// mapping of the keys in param_fields.h. Missing keys keep StudyParams::defaults(); unknown
/// sections or keys and mistyped values are errors. The result is validated.
/// @throws std::invalid_argument "SOURCE: what is wrong".
sim::StudyParams parse_study_yaml(const std::string& text, const std::string& source);

/// Reads and parses a study file.
/// @throws std::invalid_argument as parse_study_yaml, or when it cannot be read.
sim::StudyParams load_study_file(const std::string& path);

/// Every constant, by section and key, as JSON.
nlohmann::json study_params_json(const sim::StudyParams& params);

/// Every constant as a study file that parse_study_yaml reads back to the same values.
std::string study_params_yaml(const sim::StudyParams& params);

}  // namespace conav::config
