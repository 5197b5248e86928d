#include "server/core/sim/trial.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "server/core/guidance/guidance.h"

namespace conav::sim {

using guidance::MovingCircle;

TrialResult run_trial(const TrialEnvironment& env, guidance::GuidanceMode mode,
                      PilotKind pilot_kind, const StudyParams& params, bool record_trace) {
  validate(params);
  guidance::GuidanceParams gp = params.guidance;
  gp.mode = mode;
  const SimParams& sim = params.sim;

  // What the CBF sees: the map's obstacles, then the dynamic one (updated every step).
  std::vector<MovingCircle> known;
  for (const geometry::Circle& c : env.scenario.map.obstacles) {
    known.push_back({c.center, c.radius_m, Eigen::Vector2d::Zero()});
  }
  if (env.dynamic) known.push_back({env.dynamic->start_m, env.dynamic->radius_m, {0, 0}});
  std::vector<MovingCircle> unknown;
  for (const geometry::Circle& c : env.unknown) unknown.push_back({c.center, c.radius_m, {0, 0}});

  guidance::Guidance guide(gp, env.tree, env.scenario.goal, known.size());
  VirtualPilot pilot(pilot_kind, gp.k_f, gp.cbf, sim.pilot_d_safe_m2);

  TrialResult result;
  result.seed = env.seed;
  TrialMetrics& m = result.metrics;
  m.min_clearance_m = std::numeric_limits<double>::infinity();
  m.min_barrier_m2 = std::numeric_limits<double>::infinity();
  Eigen::Vector2d x = env.scenario.start.position();
  double heading = env.scenario.start.theta;
  double force_sum = 0.0;
  std::size_t steps = 0;
  const auto max_steps = static_cast<std::size_t>(std::ceil(sim.time_limit_s / sim.dt_s));
  const std::size_t trace_every = 5;
  const auto force_every = static_cast<std::size_t>(std::max(1.0, std::round(0.5 / sim.dt_s)));

  for (std::size_t k = 0; k < max_steps; ++k) {
    const double t = static_cast<double>(k) * sim.dt_s;
    if (env.dynamic) {
      known.back().center = env.dynamic->position(t);
      known.back().velocity_mps = env.dynamic->velocity(t);
    }
    const guidance::GuidanceOutput out = guide.step({x, heading, pilot.command()}, known);
    if (out.at_goal) {
      m.reached_goal = true;
      m.time_s = t;
      break;
    }
    ++steps;
    m.min_barrier_m2 = std::min(m.min_barrier_m2, out.min_barrier_m2);
    m.path_switches += out.new_path ? 1 : 0;
    m.infeasible_steps += out.qp_infeasible ? 1 : 0;
    const double f = out.force_n.norm();
    force_sum += f;
    m.peak_force_n = std::max(m.peak_force_n, f);
    if (record_trace) {
      if (k % trace_every == 0) {
        result.trace.robot.push_back(x);
        if (env.dynamic) result.trace.dynamic.push_back(known.back().center);
      }
      if (k % force_every == 0) result.trace.forces.push_back({x, out.force_n});
      if (result.trace.paths.empty() || result.trace.paths.back() != out.path_id) {
        result.trace.paths.push_back(out.path_id);
      }
    }

    pilot.update(out, x, known, unknown, sim.dt_s);  // Eq. (10).
    x += sim.dt_s * pilot.command();                 // The robot: x' = u_ref.
    if (pilot.command().norm() > 1e-9)
      heading = std::atan2(pilot.command().y(), pilot.command().x());

    // Collisions with everything physical, at the new time.
    const double t_next = t + sim.dt_s;
    double clearance = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < known.size(); ++i) {
      const Eigen::Vector2d c =
          env.dynamic && i + 1 == known.size() ? env.dynamic->position(t_next) : known[i].center;
      clearance = std::min(clearance, (x - c).norm() - known[i].radius_m - sim.robot_radius_m);
    }
    for (const MovingCircle& u : unknown) {
      clearance = std::min(clearance, (x - u.center).norm() - u.radius_m - sim.robot_radius_m);
    }
    m.min_clearance_m = std::min(m.min_clearance_m, clearance);
    if (clearance < 0.0) {
      m.collided = true;
      m.time_s = t_next;
      break;
    }
  }
  if (!m.reached_goal && !m.collided) {
    m.timed_out = true;
    m.time_s = sim.time_limit_s;
  }
  if (record_trace) result.trace.robot.push_back(x);
  m.mean_force_n = steps > 0 ? force_sum / static_cast<double>(steps) : 0.0;
  return result;
}

}  // namespace conav::sim
