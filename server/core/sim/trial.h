#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "server/core/guidance/guidance_params.h"
#include "server/core/planning/tree.h"
#include "server/core/sim/environment.h"
#include "server/core/sim/study_params.h"
#include "server/core/sim/virtual_pilot.h"

namespace conav::sim {

/// What one trial measured.
struct TrialMetrics {
  bool reached_goal = false;
  bool collided = false;  ///< Centre distance < obstacle radius + robot radius, any obstacle.
  bool timed_out = false;
  double time_s = 0.0;            ///< To the goal, the collision, or the time limit.
  double min_clearance_m = 0.0;   ///< min over time and obstacles of |x - o| - r - robot radius.
  double min_barrier_m2 = 0.0;    ///< min over time of h_i(x) (eq. (7)) over the CBF's obstacles.
  std::size_t path_switches = 0;  ///< New paths offered by Algorithm 3.
  double mean_force_n = 0.0;      ///< Mean |F| over the steps.
  double peak_force_n = 0.0;
  std::size_t infeasible_steps = 0;  ///< Steps where the CBF-QP needed a fallback.
  /// With the safety shield on: the steps where it changed the pilot's command.
  std::optional<std::size_t> shielded_steps;
};

/// What a figure of the trial needs (recorded only on request).
struct TrialTrace {
  std::vector<Eigen::Vector2d> robot;    ///< Every few steps.
  std::vector<Eigen::Vector2d> dynamic;  ///< The dynamic obstacle, at the same times.
  struct ForceSample {
    Eigen::Vector2d at;
    Eigen::Vector2d force_n;
  };
  std::vector<ForceSample> forces;        ///< Twice a second.
  std::vector<planning::NodeId> paths;    ///< Path ids in the order they were offered.
  std::vector<Eigen::Vector2d> shielded;  ///< Where the shield changed the command (unicycle).
  std::vector<double> headings;           ///< The robot's heading at each `robot` point.
};

struct TrialResult {
  std::uint64_t seed = 0;
  TrialMetrics metrics;
  TrialTrace trace;
};

/// Runs Algorithm 1 in closed loop with a virtual pilot in `env`, a fixed step dt, until the
/// goal, a collision or the time limit. params.robot.kind picks the robot: the seed's point
/// robot x' = u_ref with the pilot's u_ref' from eq. (10) (VirtualPilot), or a unicycle driven
/// through the stylus (run_unicycle_trial). With params.guidance.shield the pilot's command
/// passes the CBF before it moves the robot.
/// @throws std::invalid_argument for invalid params.
TrialResult run_trial(const TrialEnvironment& env, guidance::GuidanceMode mode, PilotKind pilot,
                      const StudyParams& params, bool record_trace = false);

/// The closed loop the hardware runs: the unicycle of params.robot (speed, turn-rate and
/// acceleration limits), the pilot acting in device space (StylusPilot), u_ref from the
/// command through command_velocity() for the CBF model, the force back through F_v/F_omega.
TrialResult run_unicycle_trial(const TrialEnvironment& env, guidance::GuidanceMode mode,
                               PilotKind pilot, const StudyParams& params, bool record_trace);

}  // namespace conav::sim
