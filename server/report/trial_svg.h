#pragma once

#include <string>

#include "server/core/sim/environment.h"
#include "server/core/sim/study_params.h"
#include "server/core/sim/trial.h"

namespace conav::report {

/// Draws one trial like the seed's Fig. 5 and 6: the map, the CBF's safe rings (red), the
/// tree (thin blue), the planner's suggested path (dashed black) and any path offered later
/// (dotted black), the dynamic obstacle (orange: faint at its start, solid where it was at
/// the end) and its swing, obstacles only
/// the pilot sees (brown, hatched ring), the robot's trajectory (solid green) and the force F
/// along it (arrows), the start (blue dot) and the goal (red x).
std::string trial_svg(const sim::TrialEnvironment& env, const sim::TrialResult& trial,
                      const sim::StudyParams& params);

}  // namespace conav::report
