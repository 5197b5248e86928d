#pragma once

#include "server/core/guidance/guidance_params.h"
#include "server/core/planning/planner_params.h"

namespace conav::guidance {

/// The planner's and the guidance's constants as tuned for the seed's study (docs/study.md:
/// the constants the seed leaves open, chosen for a fair reproduction): the study's defaults
/// and the server's. One place, so the server a site runs is the one the study measured.
struct TunedDefaults {
  planning::PlannerParams planner;
  GuidanceParams guidance;
};
TunedDefaults tuned_defaults();

}  // namespace conav::guidance
