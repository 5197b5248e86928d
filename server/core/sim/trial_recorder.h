#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "server/core/guidance/guidance.h"
#include "server/core/sim/trial.h"

namespace conav::sim {

/// What every trial's loop shares, whatever the robot: the obstacles as the CBF and the pilot
/// see them, the metrics of TrialMetrics and the trace. The loop calls, per step k:
/// move_obstacles(t), then (after the guidance step) on_step(), which says whether the robot is
/// at the goal, then after moving the robot on_moved(), which says whether it collided.
class TrialRecorder {
 public:
  TrialRecorder(const TrialEnvironment& env, const SimParams& sim, bool record_trace, bool shield);

  /// What the CBF sees: the map's obstacles, then the dynamic one (moved every step).
  std::vector<guidance::MovingCircle> known;
  /// What only the pilot sees (the disagreement scenario's obstacle).
  std::vector<guidance::MovingCircle> unknown;

  std::size_t max_steps() const { return max_steps_; }
  /// Places the dynamic obstacle at time t.
  void move_obstacles(double t);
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
  bool record_trace_;
  TrialResult result_;
  double force_sum_ = 0.0;
  std::size_t steps_ = 0;
  std::size_t max_steps_;
  static constexpr std::size_t kTraceEvery = 5;
  std::size_t force_every_;
};

}  // namespace conav::sim
