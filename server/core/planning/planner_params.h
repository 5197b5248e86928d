#pragma once

#include <cstddef>
#include <cstdint>

#include "server/core/planning/steering_law.h"

namespace conav::planning {

/// Parameters of the backward RRT* (rrt_star_planner.h). Distances are metres; radii in the
/// Park & Kuipers metric are in its units (metres plus weighted radians).
struct PlannerParams {
  SteeringParams steering;
  /// Every edge point keeps at least this distance from obstacles and the bounds (m): the
  /// robot's radius plus a margin. >= 0.
  double clearance_m = 0.25;
  /// A new node lies at most this far (position) from its nearest tree node (m). > 0.
  double max_extend_m = 1.0;
  /// RRT* neighbourhood radius min(max_rewire_radius, rewire_gamma (log n / n)^(1/3)) in the
  /// metric's units (SE(2) has dimension 3). > 0.
  double rewire_gamma = 12.0;
  double max_rewire_radius = 2.5;
  /// The nearest node is picked by the metric among this many nodes nearest by position. >= 1.
  std::size_t nearest_candidates = 10;
  /// Once x(t0) is connected, grow until this many nodes. >= 2.
  std::size_t max_nodes = 5000;
  /// Wall-clock budget (s); planning stops then even if x(t0) is not connected. > 0.
  /// Only a node budget gives a deterministic tree: keep this large for reproducible runs.
  double max_time_s = 30.0;
  /// Probability of sampling x(t0) itself until it is connected. In [0, 1).
  double start_bias = 0.05;
  /// Seed of the planner's random number generator.
  std::uint32_t seed = 1;
};

/// @throws std::invalid_argument naming the first parameter outside its range.
void validate(const PlannerParams& params);

}  // namespace conav::planning
