#include "server/core/sim/environment.h"

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "server/core/geometry/distance_field.h"
#include "server/core/planning/plan_tree.h"
#include "server/core/sim/seeds.h"

namespace conav::sim {
namespace {

using geometry::Circle;
using Rng = std::mt19937_64;

double uniform(Rng& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

/// Distance from point p to the segment [a, b].
double segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                        const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t =
      ab.squaredNorm() > 0.0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

/// Start on the left band, goal on the right band, both facing +x; statics that keep the
/// clearance (plus a margin) from both and the gap from each other.
std::optional<geometry::Scenario> random_scenario(Rng& rng, const StudyParams& p) {
  const ArenaParams& a = p.arena;
  const geometry::Bounds& b = a.bounds;
  const double keep = p.planner.clearance_m + 0.1;
  geometry::Scenario s;
  s.name = "random";
  s.map.bounds = b;
  s.start = {uniform(rng, b.x_min + keep, b.x_min + a.side_band_m),
             uniform(rng, b.y_min + 1.0, b.y_max - 1.0), 0.0};
  s.goal = {uniform(rng, b.x_max - a.side_band_m, b.x_max - keep),
            uniform(rng, b.y_min + 1.0, b.y_max - 1.0), 0.0};
  for (std::size_t i = 0; i < a.static_obstacles; ++i) {
    bool placed = false;
    for (int tries = 0; tries < 500 && !placed; ++tries) {
      const double r = uniform(rng, a.min_radius_m, a.max_radius_m);
      const Eigen::Vector2d c(uniform(rng, b.x_min + r, b.x_max - r),
                              uniform(rng, b.y_min + r, b.y_max - r));
      placed =
          (c - s.start.position()).norm() - r >= keep && (c - s.goal.position()).norm() - r >= keep;
      for (const Circle& o : s.map.obstacles) {
        placed = placed && (c - o.center).norm() >= r + o.radius_m + a.min_gap_m;
      }
      if (placed) s.map.obstacles.push_back(Circle{c, r});
    }
    if (!placed) return std::nullopt;
  }
  return s;
}

/// A pose in the building's free space: clear of its walls and circles by `keep`, facing
/// anywhere.
std::optional<geometry::Pose2> free_pose(Rng& rng, const geometry::Map& m, double keep) {
  const geometry::Bounds& b = m.bounds;
  for (int tries = 0; tries < 1000; ++tries) {
    const Eigen::Vector2d q(uniform(rng, b.x_min, b.x_max), uniform(rng, b.y_min, b.y_max));
    if (geometry::bounds_clearance_m(b, q) >= keep &&
        geometry::obstacle_clearance_m(m, q) >= keep) {
      return geometry::Pose2{q.x(), q.y(), uniform(rng, -std::numbers::pi, std::numbers::pi)};
    }
  }
  return std::nullopt;
}

/// A trip through the building: start and goal in its free space, kMinBuildingTripM apart.
std::optional<geometry::Scenario> building_scenario(Rng& rng, const StudyParams& p) {
  const double keep = p.planner.clearance_m + 0.1;
  geometry::Scenario s;
  s.name = "building";
  s.map = *p.building;
  const std::optional<geometry::Pose2> start = free_pose(rng, s.map, keep);
  if (!start) return std::nullopt;
  for (int tries = 0; tries < 100; ++tries) {
    const std::optional<geometry::Pose2> goal = free_pose(rng, s.map, keep);
    if (!goal) return std::nullopt;
    if ((goal->position() - start->position()).norm() >= kMinBuildingTripM) {
      s.start = *start;
      s.goal = *goal;
      return s;
    }
  }
  return std::nullopt;
}

/// A swing across the path at a random fraction of it, clear of statics, start and goal.
std::optional<DynamicObstacle> place_dynamic(Rng& rng, const geometry::Scenario& s,
                                             const std::vector<geometry::Pose2>& path,
                                             const StudyParams& p) {
  const DynamicObstacleParams& d = p.dynamic;
  const double amplitude = d.speed_mps / d.psi_radps;
  for (int tries = 0; tries < 50; ++tries) {
    const auto [centre, tangent] =
        point_along(path, uniform(rng, d.min_path_fraction, d.max_path_fraction));
    Eigen::Vector2d normal(-tangent.y(), tangent.x());
    if (uniform(rng, 0.0, 1.0) < 0.5) normal = -normal;
    DynamicObstacle o{centre - amplitude * normal, d.speed_mps * normal, d.psi_radps, d.radius_m};
    const Eigen::Vector2d end = o.swing_end();
    bool ok =
        s.map.bounds.contains(o.start_m, d.radius_m) && s.map.bounds.contains(end, d.radius_m);
    for (const Circle& c : s.map.obstacles) {
      ok = ok && segment_distance(c.center, o.start_m, end) >= c.radius_m + d.radius_m + 0.05;
    }
    if (s.map.grid) {  // And clear of the walls all along its swing.
      for (int i = 0; ok && i <= 40; ++i) {
        const Eigen::Vector2d q = o.start_m + (i / 40.0) * (end - o.start_m);
        ok = s.map.grid->clearance_m(q) >= d.radius_m + 0.05;
      }
    }
    // Keep it off the start and the goal, where no one could avoid it.
    const double away = d.radius_m + p.sim.robot_radius_m + 1.0;
    ok = ok && segment_distance(s.start.position(), o.start_m, end) >= away &&
         segment_distance(s.goal.position(), o.start_m, end) >= away;
    if (ok) return o;
  }
  return std::nullopt;
}

/// Fig. 6c's obstacle: on the suggested path, where the pilot can get round it on at least
/// one side (a passing point beyond the pilot's buffer, 0.5 m clear of every known
/// obstacle's safe ring and of the walls); none when the path offers no such place.
std::optional<geometry::Circle> place_unknown(Rng& rng, const geometry::Scenario& s,
                                              const std::vector<geometry::Pose2>& path,
                                              const StudyParams& p) {
  const double r = p.sim.unknown_radius_m;
  const double buffer = std::sqrt(r * r + p.sim.pilot_d_safe_m2);
  const double d_safe = p.guidance.cbf.d_safe_m2;
  for (int tries = 0; tries < 50; ++tries) {
    const auto [centre, tangent] = point_along(path, uniform(rng, 0.35, 0.65));
    const Eigen::Vector2d normal(-tangent.y(), tangent.x());
    const auto room = [&](const Eigen::Vector2d& q) {
      double clear = geometry::bounds_clearance_m(s.map.bounds, q);
      for (const Circle& c : s.map.obstacles) {
        clear =
            std::min(clear, (q - c.center).norm() - std::sqrt(c.radius_m * c.radius_m + d_safe));
      }
      return clear;
    };
    const double reach = buffer + p.sim.robot_radius_m + 0.3;
    bool overlaps = false;
    for (const Circle& c : s.map.obstacles) {
      overlaps = overlaps || (centre - c.center).norm() < r + c.radius_m + 0.1;
    }
    if (!overlaps &&
        std::max(room(centre + reach * normal), room(centre - reach * normal)) >= 0.5) {
      return Circle{centre, r};
    }
  }
  return std::nullopt;
}

}  // namespace

std::string_view to_string(ScenarioKind kind) {
  switch (kind) {
    case ScenarioKind::kRandom:
      return "random";
    case ScenarioKind::kTrap:
      return "trap";
    case ScenarioKind::kDisagreement:
      return "disagreement";
  }
  return "?";
}

ScenarioKind parse_scenario_kind(std::string_view name) {
  for (ScenarioKind k : {ScenarioKind::kRandom, ScenarioKind::kTrap, ScenarioKind::kDisagreement}) {
    if (name == to_string(k)) return k;
  }
  throw std::invalid_argument("unknown study scenario '" + std::string(name) +
                              "'; scenarios are: random, trap, disagreement");
}

std::pair<Eigen::Vector2d, Eigen::Vector2d> point_along(const std::vector<geometry::Pose2>& path,
                                                        double fraction) {
  double total = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    total += (path[i].position() - path[i - 1].position()).norm();
  }
  double target = std::clamp(fraction, 0.0, 1.0) * total;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector2d seg = path[i].position() - path[i - 1].position();
    const double len = seg.norm();
    if (len > 0.0 && target <= len)
      return {path[i - 1].position() + (target / len) * seg, seg / len};
    target -= len;
  }
  return {path.back().position(), path.back().heading()};
}

TrialEnvironment make_environment(ScenarioKind kind, std::uint64_t seed, const StudyParams& p) {
  if (p.building && kind != ScenarioKind::kRandom) {
    throw std::invalid_argument("a building (--map) takes the random scenario only, not '" +
                                std::string(to_string(kind)) + "'");
  }
  Rng rng(seed);
  TrialEnvironment env;
  env.seed = seed;
  for (env.attempts = 1; env.attempts <= 100; ++env.attempts) {
    std::optional<geometry::Scenario> s;
    if (kind == ScenarioKind::kTrap) {
      s = geometry::builtin_scenario("trap");
    } else if (p.building) {
      s = building_scenario(rng, p);
    } else {
      s = random_scenario(rng, p);
    }
    if (!s) continue;
    planning::PlannerParams planner = p.planner;
    planner.seed =
        static_cast<std::uint32_t>(mix_seed(seed, static_cast<std::uint64_t>(env.attempts)));
    const planning::PlanResult plan = planning::plan_tree(*s, planner);
    if (plan.status != planning::PlanStatus::kSolved) continue;
    env.scenario = std::move(*s);
    env.tree = plan.tree;
    env.dynamic.reset();
    env.unknown.clear();
    if (kind == ScenarioKind::kRandom && p.dynamic.enabled) {
      env.dynamic = place_dynamic(rng, env.scenario, env.tree->path(), p);
      if (!env.dynamic) continue;
    }
    if (kind == ScenarioKind::kDisagreement) {
      // Squarely on the suggested path: the pilot has to leave it.
      const std::optional<Circle> unknown = place_unknown(rng, env.scenario, env.tree->path(), p);
      if (!unknown) continue;
      env.unknown.push_back(*unknown);
    }
    return env;
  }
  throw std::runtime_error("no valid environment for seed " + std::to_string(seed) +
                           " in 100 draws: the arena is too crowded for its obstacles");
}

}  // namespace conav::sim
