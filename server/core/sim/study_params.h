#pragma once

#include <cstddef>
#include <memory>

#include "server/core/geometry/map.h"
#include "server/core/guidance/guidance_params.h"
#include "server/core/planning/planner_params.h"
#include "server/core/sim/unicycle.h"

namespace conav::sim {

/// The random environments of the seed's §IV-A: a room, static circles that do not overlap,
/// start and goal on opposite sides.
struct ArenaParams {
  geometry::Bounds bounds{0.0, 0.0, 10.0, 10.0};
  std::size_t static_obstacles = 9;
  double min_radius_m = 0.4;
  double max_radius_m = 0.8;
  /// Free space between any two obstacles' boundaries (m): enough for the robot to pass.
  double min_gap_m = 0.9;
  /// Start within this of the left wall, goal within this of the right wall (m).
  double side_band_m = 1.5;
};

/// The dynamic obstacle: x_obs' = v_dyn sin(psi t) (seed §IV-A), placed so that it
/// oscillates across the suggested path, where the path has covered a random fraction.
struct DynamicObstacleParams {
  bool enabled = true;
  double radius_m = 0.4;
  double speed_mps = 0.5;  ///< |v_dyn|: the peak speed. The swing is 2 |v_dyn| / psi.
  double psi_radps = 0.4;
  double min_path_fraction = 0.3;
  double max_path_fraction = 0.7;
};

/// The virtual pilot and the simulation clock.
struct SimParams {
  double dt_s = 0.01;           ///< Fixed step; k_f dt < 1 keeps eq. (10)'s Euler step stable.
  double time_limit_s = 60.0;   ///< A trial that has not reached the goal by then timed out.
  double robot_radius_m = 0.2;  ///< Collision: centre distance < obstacle radius + this.
  /// The disagreeing pilot (Fig. 6c): its own barrier buffer (m^2) around the obstacle the
  /// robot does not know, so it detours well beyond d_max.
  double pilot_d_safe_m2 = 1.2;
  double unknown_radius_m = 0.5;
};

/// How far apart a building trial's start and goal are at least (m).
inline constexpr double kMinBuildingTripM = 5.0;

/// Every constant of a study: one documented set (deploy/study.yaml is the same).
struct StudyParams {
  ArenaParams arena;
  DynamicObstacleParams dynamic;
  SimParams sim;
  planning::PlannerParams planner;
  guidance::GuidanceParams guidance;
  UnicycleParams robot;  ///< Its kind (point, the default, or unicycle) and the unicycle's limits.
  /// A building to run the random trials in (`conav-sim study --map`) instead of the arena:
  /// its walls and circles are the statics; starts and goals are drawn in its free space at
  /// least kMinBuildingTripM apart. Null: the arena (the seed's study).
  std::shared_ptr<const geometry::Map> building;

  /// The defaults used for the seed's reproduction: planner clearance covering the CBF's safe
  /// ring, 2,000-node trees, and the guidance constants the seed leaves unstated.
  static StudyParams defaults();
};

/// @throws std::invalid_argument naming the first value out of range, including pairs that
///   contradict (k_f dt >= 1, a robot wider than the planner's clearance, radii inverted).
void validate(const StudyParams& params);

}  // namespace conav::sim
