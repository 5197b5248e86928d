// Guidance benchmarks. Run: build/bin/conav_guidance_bench
// One step of Algorithm 1 as the server runs it per pilot command, and Algorithm 3 on the
// edge index against the seed's scan of every edge, in the same run.
#include <limits>
#include <random>

#include <benchmark/benchmark.h>

#include "server/core/guidance/guidance.h"
#include "server/core/guidance/path_tracker.h"
#include "server/core/guidance/qp2d.h"
#include "server/core/planning/plan_tree.h"

namespace conav::guidance {
namespace {

std::shared_ptr<const planning::PlannedTree> tree_of(std::size_t nodes) {
  planning::silence_planner_info_logs();
  planning::PlannerParams p;
  p.max_nodes = nodes;
  p.max_time_s = 600;
  return planning::plan_tree(geometry::builtin_scenario("default"), p).tree;
}

const std::shared_ptr<const planning::PlannedTree>& tree_5k() {
  static const auto t = tree_of(5000);
  return t;
}

const std::shared_ptr<const planning::PlannedTree>& tree_10k() {
  static const auto t = tree_of(10000);
  return t;
}

// The map's 9 obstacles plus one moving one, and for 100 more small ones scattered round.
std::vector<MovingCircle> obstacles(std::size_t count) {
  std::vector<MovingCircle> out;
  for (const auto& c : geometry::builtin_scenario("default").map.obstacles) {
    out.push_back({c.center, c.radius_m, {0, 0}});
  }
  out.push_back({{5.0, 6.0}, 0.4, {0.3, 0.0}});
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  while (out.size() < count) out.push_back({{u(rng), u(rng)}, 0.1, {0, 0}});
  out.resize(count);
  return out;
}

void BM_GuidanceStep(benchmark::State& state) {
  const auto obs = obstacles(static_cast<std::size_t>(state.range(0)));
  const auto& tree = tree_5k();
  const geometry::Scenario s = geometry::builtin_scenario("default");
  Guidance g(GuidanceParams{}, tree, s.goal, obs.size());
  // Walk the robot along the suggested path, 5 cm off it, as a pilot following it would.
  const auto& path = tree->path();
  std::size_t i = 0;
  for (auto _ : state) {
    const geometry::Pose2& p = path[i];
    i = (i + 1) % (path.size() - 30);
    const GuidanceOutput out = g.step(
        GuidanceInput{p.position() + Eigen::Vector2d(0.0, 0.05), p.theta, 0.5 * p.heading()}, obs);
    benchmark::DoNotOptimize(out.force_n);
    if (i == 0) {
      state.PauseTiming();
      g = Guidance(GuidanceParams{}, tree, s.goal, obs.size());  // Back to the start.
      state.ResumeTiming();
    }
  }
  state.counters["path_points"] = static_cast<double>(path.size());
}
BENCHMARK(BM_GuidanceStep)->Arg(10)->Arg(100);

std::vector<Eigen::Vector2d> queries() {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  std::vector<Eigen::Vector2d> q;
  for (int i = 0; i < 1024; ++i) q.emplace_back(u(rng), u(rng));
  return q;
}

void BM_NewPathIndexed(benchmark::State& state) {
  const auto& tree = tree_10k();
  const auto q = queries();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(find_new_branch(*tree, q[i++ & 1023], 2.0));
  state.counters["edge_points"] = static_cast<double>(tree->edge_index().num_points());
}
BENCHMARK(BM_NewPathIndexed);

void BM_NewPathScan(benchmark::State& state) {
  const auto& tree = tree_10k();
  const auto q = queries();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(find_new_branch_by_scan(tree->tree(), q[i++ & 1023], 2.0));
  }
}
BENCHMARK(BM_NewPathScan)->Unit(benchmark::kMicrosecond);

// Algorithm 2's nearest point, from the robot near the path's start (so most of the path is
// still ahead), with the scan that skips edges too far to matter against the plain scan of
// every point (the baseline, as TreePath::nearest did before).
std::pair<TreePath, std::vector<Eigen::Vector2d>> path_and_robots() {
  TreePath path(tree_10k()->tree());
  path.assign(tree_10k()->start_node());
  std::vector<Eigen::Vector2d> robots;
  for (std::size_t i = 0; i < 40 && i < path.size(); ++i) {
    robots.push_back(path.point(i) + Eigen::Vector2d(0.0, 0.05));
  }
  return {std::move(path), std::move(robots)};
}

void BM_NearestSkippingEdges(benchmark::State& state) {
  const auto [path, robots] = path_and_robots();
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(path.nearest(robots[k], 0));
    k = (k + 1) % robots.size();
  }
  state.counters["points"] = static_cast<double>(path.size());
}
BENCHMARK(BM_NearestSkippingEdges);

void BM_NearestEveryPoint(benchmark::State& state) {
  const auto [path, robots] = path_and_robots();
  std::vector<Eigen::Vector2d> points;
  for (std::size_t i = 0; i < path.size(); ++i) points.push_back(path.point(i));
  std::size_t k = 0;
  for (auto _ : state) {
    double best = std::numeric_limits<double>::infinity();
    std::size_t at = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double d = (points[i] - robots[k]).squaredNorm();
      if (d < best) {
        best = d;
        at = i;
      }
    }
    benchmark::DoNotOptimize(at);
    k = (k + 1) % robots.size();
  }
  state.counters["points"] = static_cast<double>(points.size());
}
BENCHMARK(BM_NearestEveryPoint);

void BM_Qp2d(benchmark::State& state) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<HalfPlane> cs;
  for (int i = 0; i < state.range(0); ++i) {
    const Eigen::Vector2d a(u(rng), u(rng));
    cs.push_back({a, -std::abs(u(rng)) * 0.5});
  }
  for (auto _ : state) benchmark::DoNotOptimize(solve_qp2d({u(rng) * 3, u(rng) * 3}, cs));
}
BENCHMARK(BM_Qp2d)->Arg(10)->Arg(100);

}  // namespace
}  // namespace conav::guidance
