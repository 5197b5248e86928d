#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "server/core/guidance/grid_obstacles.h"
#include "server/core/guidance/guidance.h"
#include "server/core/sim/trial.h"

namespace conav::sim {

/// What every trial's loop shares, whatever the robot: the obstacles as the CBF and the pilot
/// see them, the metrics of TrialMetrics and the trace. The loop calls, per step k:
/// move_obstacles(t), then (after the guidance step) on_step(), which says whether the robot is
/// at the goal, then after moving the robot on_moved(), which says whether it collided.
class TrialRecorder {
 public:
  /// `guidance` says how far and how many of a grid map's cells the CBF sees.
  TrialRecorder(const TrialEnvironment& env, const SimParams& sim,
                const guidance::GuidanceParams& guidance, bool record_trace, bool shield);

  /// What the CBF sees: the map's obstacles, then the dynamic one (moved every step), then on
  /// a grid map the blocking cells near the robot (see_grid).
  std::vector<guidance::MovingCircle> known;
  /// The most obstacles `known` holds: what the guidance and the shield reserve for.
  std::size_t capacity() const { return known.capacity(); }
  /// What only the pilot sees (the disagreement scenario's obstacle).
  std::vector<guidance::MovingCircle> unknown;

  std::size_t max_steps() const { return max_steps_; }
  /// Places the dynamic obstacle at time t.
  void move_obstacles(double t);
  /// On a grid map, makes the cells near `x` the last of `known` (as a session does before
  /// each guidance step); nothing otherwise.
  void see_grid(const Eigen::Vector2d& x);
  /// Records the guidance step k at time t with the robot at (x, heading). Returns true when
  /// the robot is at the goal: the trial is over.
  bool on_step(std::size_t k, double t, const guidance::GuidanceOutput& out,
               const Eigen::Vector2d& x, double heading);
  /// The shield changed the command of step k (with the shield on).
  void on_shielded(std::size_t k, const Eigen::Vector2d& x);
  /// Records the robot's new position at t_next. Returns true on a collision: it is over.
  bool on_moved(const Eigen::Vector2d& x, double t_next);
  /// The result, with the robot's final position.
  TrialResult finish(const Eigen::Vector2d& x, double heading);

 private:
  const TrialEnvironment& env_;
  const SimParams& sim_;
  std::size_t dynamic_ = 0;     ///< The dynamic obstacle's index in `known` (when there is one).
  std::size_t grid_first_ = 0;  ///< Where the grid's cells start in `known`.
  std::optional<guidance::GridObstacles> grid_;
  bool record_trace_;
  TrialResult result_;
  double force_sum_ = 0.0;
  std::size_t steps_ = 0;
  std::size_t max_steps_;
  static constexpr std::size_t kTraceEvery = 5;
  std::size_t force_every_;
};

}  // namespace conav::sim
