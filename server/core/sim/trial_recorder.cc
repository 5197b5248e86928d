#include "server/core/sim/trial_recorder.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace conav::sim {
namespace {

using guidance::MovingCircle;

/// min over every physical obstacle of |x - c| - r - robot radius at time `t`: the circles
/// (`circles`: the map's, then the dynamic one at `dynamic`, placed by `env` at t), the grid's
/// blocking cells (the distance field's lower bound: a graze within a cell's diagonal of a
/// wall counts as a collision), and what only the pilot sees.
double physical_clearance(const Eigen::Vector2d& x, const TrialEnvironment& env,
                          std::span<const MovingCircle> circles, std::size_t dynamic,
                          std::span<const MovingCircle> unknown, double robot_radius_m, double t) {
  double clearance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < circles.size(); ++i) {
    const Eigen::Vector2d c =
        env.dynamic && i == dynamic ? env.dynamic->position(t) : circles[i].center;
    clearance = std::min(clearance, (x - c).norm() - circles[i].radius_m - robot_radius_m);
  }
  if (env.scenario.map.grid) {
    clearance = std::min(clearance, env.scenario.map.grid->clearance_m(x) - robot_radius_m);
  }
  for (const MovingCircle& u : unknown) {
    clearance = std::min(clearance, (x - u.center).norm() - u.radius_m - robot_radius_m);
  }
  return clearance;
}

}  // namespace

TrialRecorder::TrialRecorder(const TrialEnvironment& env, const SimParams& sim,
                             const guidance::GuidanceParams& guidance, bool record_trace,
                             bool shield)
    : env_(env),
      sim_(sim),
      record_trace_(record_trace),
      max_steps_(static_cast<std::size_t>(std::ceil(sim.time_limit_s / sim.dt_s))),
      force_every_(static_cast<std::size_t>(std::max(1.0, std::round(0.5 / sim.dt_s)))) {
  for (const geometry::Circle& c : env.scenario.map.obstacles) {
    known.push_back({c.center, c.radius_m, Eigen::Vector2d::Zero()});
  }
  dynamic_ = known.size();
  if (env.dynamic) known.push_back({env.dynamic->start_m, env.dynamic->radius_m, {0, 0}});
  grid_first_ = known.size();
  if (env.scenario.map.grid) {
    grid_.emplace(env.scenario.map.grid, guidance.grid_range_m, guidance.grid_max_constraints);
    known.reserve(grid_first_ + grid_->max_cells());
  }
  for (const geometry::Circle& c : env.unknown) unknown.push_back({c.center, c.radius_m, {0, 0}});
  result_.seed = env.seed;
  TrialMetrics& m = result_.metrics;
  if (shield) m.shielded_steps = 0;
  m.min_clearance_m = std::numeric_limits<double>::infinity();
  m.min_barrier_m2 = std::numeric_limits<double>::infinity();
}

void TrialRecorder::move_obstacles(double t) {
  if (!env_.dynamic) return;
  known[dynamic_].center = env_.dynamic->position(t);
  known[dynamic_].velocity_mps = env_.dynamic->velocity(t);
}

void TrialRecorder::see_grid(const Eigen::Vector2d& x) {
  if (grid_) grid_->update(x, known, grid_first_);
}

bool TrialRecorder::on_step(std::size_t k, double t, const guidance::GuidanceOutput& out,
                            const Eigen::Vector2d& x, double heading) {
  TrialMetrics& m = result_.metrics;
  if (out.at_goal) {
    m.reached_goal = true;
    m.time_s = t;
    return true;
  }
  ++steps_;
  m.min_barrier_m2 = std::min(m.min_barrier_m2, out.min_barrier_m2);
  m.path_switches += out.new_path ? 1 : 0;
  m.infeasible_steps += out.qp_infeasible ? 1 : 0;
  const double f = out.force_n.norm();
  force_sum_ += f;
  m.peak_force_n = std::max(m.peak_force_n, f);
  if (record_trace_) {
    TrialTrace& trace = result_.trace;
    if (k % kTraceEvery == 0) {
      trace.robot.push_back(x);
      trace.headings.push_back(heading);
      if (env_.dynamic) trace.dynamic.push_back(known[dynamic_].center);
    }
    if (k % force_every_ == 0) trace.forces.push_back({x, out.force_n});
    if (trace.paths.empty() || trace.paths.back() != out.path_id) {
      trace.paths.push_back(out.path_id);
    }
  }
  return false;
}

void TrialRecorder::on_shielded(std::size_t k, const Eigen::Vector2d& x) {
  ++*result_.metrics.shielded_steps;
  if (record_trace_ && k % kTraceEvery == 0) result_.trace.shielded.push_back(x);
}

bool TrialRecorder::on_moved(const Eigen::Vector2d& x, double t_next) {
  TrialMetrics& m = result_.metrics;
  const double clearance = physical_clearance(x, env_, std::span(known).first(grid_first_),
                                              dynamic_, unknown, sim_.robot_radius_m, t_next);
  m.min_clearance_m = std::min(m.min_clearance_m, clearance);
  if (clearance < 0.0) {
    m.collided = true;
    m.time_s = t_next;
    return true;
  }
  return false;
}

TrialResult TrialRecorder::finish(const Eigen::Vector2d& x, double heading) {
  TrialMetrics& m = result_.metrics;
  if (!m.reached_goal && !m.collided) {
    m.timed_out = true;
    m.time_s = sim_.time_limit_s;
  }
  if (record_trace_) {
    result_.trace.robot.push_back(x);
    result_.trace.headings.push_back(heading);
  }
  m.mean_force_n = steps_ > 0 ? force_sum_ / static_cast<double>(steps_) : 0.0;
  return std::move(result_);
}

}  // namespace conav::sim
