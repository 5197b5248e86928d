#include "server/core/sim/trial.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "server/core/guidance/guidance.h"
#include "server/core/sim/trial_recorder.h"

namespace conav::sim {

TrialResult run_trial(const TrialEnvironment& env, guidance::GuidanceMode mode,
                      PilotKind pilot_kind, const StudyParams& params, bool record_trace) {
  validate(params);
  if (params.robot.kind == RobotKind::kUnicycle) {
    return run_unicycle_trial(env, mode, pilot_kind, params, record_trace);
  }
  guidance::GuidanceParams gp = params.guidance;
  gp.mode = mode;
  const SimParams& sim = params.sim;
  TrialRecorder rec(env, sim, gp, record_trace, gp.shield);
  guidance::Guidance guide(gp, env.tree, env.scenario.goal, rec.capacity());
  VirtualPilot pilot(pilot_kind, gp.k_f, gp.cbf, sim.pilot_d_safe_m2);
  // The shield of a fully actuated robot: the CBF-QP of eq. (8) on the pilot's own u_ref.
  std::optional<guidance::CbfFilter> shield;
  if (gp.shield) shield.emplace(gp.cbf, rec.capacity());

  Eigen::Vector2d x = env.scenario.start.position();
  double heading = env.scenario.start.theta;
  for (std::size_t k = 0; k < rec.max_steps(); ++k) {
    const double t = static_cast<double>(k) * sim.dt_s;
    rec.move_obstacles(t);
    rec.see_grid(x);
    const guidance::GuidanceOutput out = guide.step({x, heading, pilot.command()}, rec.known);
    if (rec.on_step(k, t, out, x, heading)) break;

    pilot.update(out, x, rec.known, rec.unknown, sim.dt_s);  // Eq. (10).
    Eigen::Vector2d u = pilot.command();
    if (shield) {
      const guidance::CbfResult s = shield->filter(x, u, rec.known);
      if ((s.u - u).norm() > 1e-9) rec.on_shielded(k, x);
      u = s.u;
    }
    x += sim.dt_s * u;  // The robot: x' = u_ref.
    if (u.norm() > 1e-9) heading = std::atan2(u.y(), u.x());
    // Collisions with everything physical, at the new time.
    if (rec.on_moved(x, t + sim.dt_s)) break;
  }
  return rec.finish(x, heading);
}

}  // namespace conav::sim
