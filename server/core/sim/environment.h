#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "server/core/geometry/scenario.h"
#include "server/core/planning/planned_tree.h"
#include "server/core/sim/dynamic_obstacle.h"
#include "server/core/sim/study_params.h"

namespace conav::sim {

enum class ScenarioKind {
  kRandom,  ///< The seed's study: random statics, one dynamic obstacle on the path.
  kTrap,    ///< The built-in cup (seed Fig. 2); no dynamic obstacle.
  /// Fig. 6c: random statics and an obstacle the robot does not know, on the suggested path
  /// where there is room to get round it; no dynamic obstacle.
  kDisagreement,
};

/// "random", "trap", "disagreement".
std::string_view to_string(ScenarioKind kind);
/// @throws std::invalid_argument for any other name.
ScenarioKind parse_scenario_kind(std::string_view name);

/// One trial's world. The planner saw `scenario` only (its static obstacles); the CBF sees
/// those and `dynamic`; nobody but the pilot sees `unknown`.
struct TrialEnvironment {
  geometry::Scenario scenario;
  std::shared_ptr<const planning::PlannedTree> tree;  ///< Grown from the goal to the start.
  std::optional<DynamicObstacle> dynamic;
  std::vector<geometry::Circle> unknown;
  std::uint64_t seed = 0;
  int attempts = 0;  ///< Environments drawn until one was valid and solvable.
};

/// Draws the environment of trial `seed`: the same seed always gives the same environment.
/// Environments where the planner cannot connect the start, or the dynamic obstacle finds no
/// clear swing across the path, are drawn again (counted in `attempts`).
/// With params.building, the random scenario's start and goal are drawn in the building.
/// @throws std::runtime_error when 100 draws in a row fail (the arena is too crowded);
///   std::invalid_argument for a building with another scenario than the random one.
TrialEnvironment make_environment(ScenarioKind kind, std::uint64_t seed, const StudyParams& params);

/// The point at `fraction` (0..1) of a polyline's length, and the unit tangent there.
std::pair<Eigen::Vector2d, Eigen::Vector2d> point_along(const std::vector<geometry::Pose2>& path,
                                                        double fraction);

}  // namespace conav::sim
