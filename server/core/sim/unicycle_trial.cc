#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "server/core/guidance/guidance.h"
#include "server/core/guidance/shield.h"
#include "server/core/sim/stylus_pilot.h"
#include "server/core/sim/trial.h"
#include "server/core/sim/trial_recorder.h"

namespace conav::sim {

TrialResult run_unicycle_trial(const TrialEnvironment& env, guidance::GuidanceMode mode,
                               PilotKind pilot_kind, const StudyParams& params, bool record_trace) {
  guidance::GuidanceParams gp = params.guidance;
  gp.mode = mode;
  const SimParams& sim = params.sim;
  const UnicycleParams& robot = params.robot;

  TrialRecorder rec(env, sim, gp, record_trace, gp.shield);
  guidance::Guidance guide(gp, env.tree, env.scenario.goal, rec.capacity());
  std::optional<guidance::Shield> shield;
  if (gp.shield) shield.emplace(gp, rec.capacity());
  // The station's mapping, with the robot's limits as its command limits.
  stylus::StylusMapping mapping;
  mapping.max_speed_mps = robot.max_speed_mps;
  mapping.max_yaw_rate_radps = robot.max_yaw_rate_radps;
  // The study's hand never re-engages on its own: the seed's pilot, and results comparable
  // with the tables measured before conav-sim-haptic's hand learnt to.
  StylusPilot pilot(pilot_kind, gp, sim.pilot_d_safe_m2, stylus::StylusHand{.reengage_s = 0.0},
                    mapping);
  guidance::ForceSetpoint model = guidance::setpoint_of(gp, {}, 0.0);  // For command_velocity.

  UnicycleState state;
  state.pose = env.scenario.start;
  for (std::size_t k = 0; k < rec.max_steps(); ++k) {
    const double t = static_cast<double>(k) * sim.dt_s;
    rec.move_obstacles(t);
    rec.see_grid(state.pose.position());
    const stylus::StylusMapping::Command cmd = pilot.command();
    model.heading_rad = state.pose.theta;
    const Eigen::Vector2d u_ref =
        guidance::command_velocity(model, cmd.speed_mps, cmd.yaw_rate_radps);
    const guidance::GuidanceOutput out = guide.step(
        {state.pose.position(), state.pose.theta, u_ref, state.speed_mps, state.yaw_rate_radps},
        rec.known);
    if (rec.on_step(k, t, out, state.pose.position(), state.pose.theta)) break;

    // The command that drives the robot: the pilot's, or what the shield lets through.
    guidance::Twist drive{cmd.speed_mps, cmd.yaw_rate_radps};
    if (shield) {
      const guidance::ShieldResult s =
          shield->filter(state.pose, cmd.speed_mps, cmd.yaw_rate_radps, rec.known,
                         {state.speed_mps, state.yaw_rate_radps});
      drive = s.twist;
      if (s.shielded) rec.on_shielded(k, state.pose.position());
    }
    pilot.update(out, u_ref, state, rec.known, rec.unknown, sim.dt_s);
    step_unicycle(state, drive.speed_mps, drive.yaw_rate_radps, robot, sim.dt_s);
    if (rec.on_moved(state.pose.position(), t + sim.dt_s)) break;
  }
  return rec.finish(state.pose.position(), state.pose.theta);
}

}  // namespace conav::sim
