#include "server/report/study_json.h"

#include <string>

#include "server/config/study_config.h"

namespace conav::report {

using nlohmann::json;

json trial_json(const sim::TrialResult& t) {
  const sim::TrialMetrics& m = t.metrics;
  json j{{"seed", t.seed},
         {"reached_goal", m.reached_goal},
         {"collided", m.collided},
         {"timed_out", m.timed_out},
         {"time_s", m.time_s},
         {"min_clearance_m", m.min_clearance_m},
         {"min_barrier_m2", m.min_barrier_m2},
         {"path_switches", m.path_switches},
         {"mean_force_n", m.mean_force_n},
         {"peak_force_n", m.peak_force_n},
         {"infeasible_steps", m.infeasible_steps}};
  if (m.shielded_steps) j["shielded_steps"] = *m.shielded_steps;  // Only with the shield on.
  return j;
}

json study_json(const sim::StudyOptions& o, const sim::StudySummary& s,
                const sim::StudyParams& params) {
  json params_json = config::study_params_json(params);
  // Chosen per run, like the mode, so not keys of the study file: the robot and its CBF.
  params_json["robot"]["model"] = std::string(sim::to_string(params.robot.kind));
  params_json["guidance"]["cbf_model"] =
      std::string(guidance::to_string(params.guidance.cbf_model));
  json j{{"mode", std::string(guidance::to_string(o.mode))},
         {"scenario", std::string(sim::to_string(o.scenario))},
         {"pilot", std::string(sim::to_string(o.pilot))},
         {"building", params.building ? json(o.building_name) : json(nullptr)},
         {"seed", o.seed},
         {"threads", o.threads},
         {"trials", s.trials},
         {"reached_goal", s.reached_goal},
         {"collisions", s.collisions},
         {"timeouts", s.timeouts},
         {"mean_time_to_goal_s", s.mean_time_to_goal_s},
         {"min_clearance_m", s.min_clearance_m},
         {"path_switches", s.path_switches},
         {"mean_force_n", s.mean_force_n},
         {"wall_time_s", s.wall_time_s},
         {"params", params_json}};
  if (params.guidance.shield) j["shielded_steps"] = s.shielded_steps;
  return j;
}

}  // namespace conav::report
