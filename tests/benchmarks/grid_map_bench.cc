// Grid-map benchmarks. Run: build/bin/conav_grid_map_bench
// The distance field's build at 1,000^2-4,000^2 cells (and its memory), the planner on the
// office floor and on a 2,000^2-cell grid against the default circle map, and one guidance
// step with a grid's cells (found and handed to the CBF, as a session does) against the
// circle map's, all in the same run.
#include <random>

#include <benchmark/benchmark.h>

#include "server/config/map_yaml.h"
#include "server/core/geometry/distance_field.h"
#include "server/core/guidance/grid_obstacles.h"
#include "server/core/guidance/guidance.h"
#include "server/core/planning/plan_tree.h"

namespace conav {
namespace {

/// A building-like grid of n x n cells at 0.05 m: walls every 10 m with 1 m doors, desks.
geometry::OccupancyGrid building(std::uint32_t n) {
  geometry::OccupancyGrid g;
  g.width = g.height = n;
  g.resolution_m = 0.05;
  g.cells.assign(std::size_t{n} * n, 0);
  for (std::uint32_t y = 0; y < n; ++y) {
    for (std::uint32_t x = 0; x < n; ++x) {
      const bool wall_x = x % 200 < 3 && y % 200 > 20, wall_y = y % 200 < 3 && x % 200 > 20;
      if (wall_x || wall_y) g.cells[g.index(x, y)] = 100;
    }
  }
  std::mt19937 rng(3);
  std::uniform_int_distribution<std::uint32_t> u(0, n - 40);
  for (std::uint32_t k = 0; k < n / 4; ++k) {  // Desks of 32 x 16 cells.
    const std::uint32_t x0 = u(rng), y0 = u(rng);
    for (std::uint32_t y = y0; y < y0 + 16; ++y) {
      for (std::uint32_t x = x0; x < x0 + 32; ++x) g.cells[g.index(x, y)] = 100;
    }
  }
  return g;
}

/// Frees the 2 m square about cell (cx, cy) (a start or a goal).
void clear_around(geometry::OccupancyGrid& g, std::uint32_t cx, std::uint32_t cy) {
  for (std::uint32_t y = cy - 20; y <= cy + 20; ++y) {
    for (std::uint32_t x = cx - 20; x <= cx + 20; ++x) g.cells[g.index(x, y)] = 0;
  }
}

void BM_DistanceFieldBuild(benchmark::State& state) {
  const geometry::OccupancyGrid g = building(static_cast<std::uint32_t>(state.range(0)));
  std::size_t bytes = 0;
  for (auto _ : state) {
    const geometry::DistanceField f(g);
    bytes = f.bytes();
    benchmark::DoNotOptimize(f.nearest(0, 0));
  }
  state.counters["MB"] = static_cast<double>(bytes) / 1e6;
}
BENCHMARK(BM_DistanceFieldBuild)->Arg(1000)->Arg(2000)->Arg(4000)->Unit(benchmark::kMillisecond);

const geometry::Scenario& office() {
  static const geometry::Scenario s = [] {
    const config::MapDocument d =
        config::load_map_file(CONAV_SOURCE_DIR "/deploy/maps/office.yaml");
    return geometry::Scenario{"office", d.map, *d.start, *d.goal};
  }();
  return s;
}

const geometry::Scenario& grid_2000() {
  static const geometry::Scenario s = [] {
    geometry::Scenario out;
    out.name = "grid-2000";
    geometry::OccupancyGrid g = building(2000);
    clear_around(g, 100, 100);
    clear_around(g, 1900, 1900);
    out.map.grid = std::make_shared<geometry::DistanceField>(std::move(g));
    out.map.bounds = out.map.grid->grid().extent();
    out.start = {5.0, 5.0, 0.0};
    out.goal = {95.0, 95.0, 0.0};
    return out;
  }();
  return s;
}

/// Planning to state.range(0) nodes; range(1): 0 the default circle map, 1 the office, 2 the
/// 2,000^2-cell building.
void BM_Plan(benchmark::State& state) {
  planning::silence_planner_info_logs();
  const geometry::Scenario& s = state.range(1) == 0   ? geometry::builtin_scenario("default")
                                : state.range(1) == 1 ? office()
                                                      : grid_2000();
  planning::PlannerParams p;
  p.max_nodes = static_cast<std::size_t>(state.range(0));
  p.max_time_s = 600;
  for (auto _ : state) {
    const planning::PlanResult r = planning::plan_tree(s, p);
    benchmark::DoNotOptimize(r.tree);
  }
}
BENCHMARK(BM_Plan)
    ->ArgsProduct({{2000, 5000}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

/// The grid's cells near the robot alone (what a session adds to each step), along the
/// office's path.
void BM_NearbyCells(benchmark::State& state) {
  planning::silence_planner_info_logs();
  const geometry::Scenario& s = office();
  planning::PlannerParams pp;
  pp.max_nodes = 2000;
  const auto tree = planning::plan_tree(s, pp).tree;
  std::vector<Eigen::Vector2d> cells(16);
  const auto& path = tree->path();
  std::size_t i = 0, found = 0;
  for (auto _ : state) {
    found += s.map.grid->nearby_cells(path[i].position(), 2.0, cells);
    i = (i + 1) % path.size();
  }
  state.counters["cells"] = static_cast<double>(found) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_NearbyCells);

/// One guidance step along the suggested path; range(0): 0 the default circle map's 9
/// obstacles, 1 the office's grid cells near the robot (GridObstacles, as a session).
void BM_GuidanceStepMap(benchmark::State& state) {
  planning::silence_planner_info_logs();
  const bool grid = state.range(0) == 1;
  const auto substeps = static_cast<std::size_t>(state.range(1));
  const geometry::Scenario s = grid ? office() : geometry::builtin_scenario("default");
  planning::PlannerParams pp;
  pp.max_nodes = 5000;
  const auto tree = planning::plan_tree(s, pp).tree;
  const guidance::GuidanceParams gp;
  std::vector<guidance::MovingCircle> obs;
  for (const auto& c : s.map.obstacles) obs.push_back({c.center, c.radius_m, {0, 0}});
  const std::size_t first = obs.size();
  obs.reserve(first + gp.grid_max_constraints);
  std::optional<guidance::GridObstacles> cells;
  if (grid) cells.emplace(s.map.grid, gp.grid_range_m, gp.grid_max_constraints);
  guidance::Guidance g(gp, tree, s.goal, first + gp.grid_max_constraints);
  const auto& path = tree->path();
  std::size_t i = 0;
  for (auto _ : state) {
    // range(1) steps a step takes between path points: 1, or 100 (0.5 mm a step: a pilot
    // at 0.5 m/s and 1 kHz).
    const geometry::Pose2& p = path[i / substeps];
    const double along = static_cast<double>(i % substeps) / static_cast<double>(substeps);
    i = (i + 1) % ((path.size() - 30) * substeps);
    const Eigen::Vector2d x = (1.0 - along) * p.position() +
                              along * path[i / substeps + 1].position() +
                              Eigen::Vector2d(0.0, 0.05);
    if (cells) cells->update(x, obs, first);  // As the session does.
    const guidance::GuidanceOutput out = g.step({x, p.theta, 0.5 * p.heading()}, obs);
    benchmark::DoNotOptimize(out.force_n);
    if (i == 0) {
      state.PauseTiming();
      g = guidance::Guidance(gp, tree, s.goal, first + gp.grid_max_constraints);
      state.ResumeTiming();
    }
  }
}
BENCHMARK(BM_GuidanceStepMap)->ArgsProduct({{0, 1}, {1, 100}});

}  // namespace
}  // namespace conav
