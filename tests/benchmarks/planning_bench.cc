// Planner benchmarks. Run: build/bin/conav_planning_bench
// Our backward RRT* and OMPL's stock RRTstar grow on the same SE(2) space information (same
// bounds, same validity checker) in the same run, so their ratio is what to read.
#include <random>

#include <benchmark/benchmark.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

#include "server/core/geometry/scenario.h"
#include "server/core/planning/ompl_problem.h"
#include "server/core/planning/plan_tree.h"

namespace conav::planning {
namespace {

namespace ob = ompl::base;
using geometry::Pose2;

std::vector<std::pair<Pose2, Pose2>> random_pairs(double r_min, double r_max) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> r(r_min, r_max), a(-M_PI, M_PI);
  std::vector<std::pair<Pose2, Pose2>> pairs;
  for (int i = 0; i < 1024; ++i) {
    const double d = r(rng), bearing = a(rng);
    pairs.push_back({{0, 0, a(rng)}, {d * std::cos(bearing), d * std::sin(bearing), a(rng)}});
  }
  return pairs;
}

void BM_ParkKuipersDistance(benchmark::State& state) {
  const auto pairs = random_pairs(0.1, 5.0);
  const MetricParams k;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& [a, b] = pairs[i++ & 1023];
    benchmark::DoNotOptimize(park_kuipers_distance(a, b, k));
  }
}
BENCHMARK(BM_ParkKuipersDistance);

// One edge as the planner makes them: 0.5 to 1 m apart, any headings.
void BM_SteerTrajectory(benchmark::State& state) {
  const auto pairs = random_pairs(0.5, 1.0);
  const SteeringLaw law{SteeringParams{}};
  std::vector<Pose2> out;
  out.reserve(1024);
  std::size_t i = 0, points = 0;
  for (auto _ : state) {
    const auto& [a, b] = pairs[i++ & 1023];
    benchmark::DoNotOptimize(law.steer(a, b, out));
    points += out.size();
  }
  state.counters["points_per_edge"] =
      benchmark::Counter(static_cast<double>(points) / static_cast<double>(state.iterations()));
}
BENCHMARK(BM_SteerTrajectory);

void BM_BackwardRrtStar(benchmark::State& state) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  PlannerParams p;
  p.max_nodes = static_cast<std::size_t>(state.range(0));
  p.max_time_s = 600.0;
  const geometry::Scenario s = geometry::builtin_scenario("default");
  std::size_t bytes = 0, nodes = 0;
  for (auto _ : state) {
    const PlanResult r = plan_tree(s, p);
    bytes = r.tree->memory_bytes();
    nodes = r.tree->tree().size();
    benchmark::DoNotOptimize(r.tree->path_cost());
  }
  state.counters["nodes"] = static_cast<double>(nodes);
  state.counters["tree_MB"] = static_cast<double>(bytes) / 1e6;
  state.counters["bytes_per_node"] = static_cast<double>(bytes) / static_cast<double>(nodes);
}
BENCHMARK(BM_BackwardRrtStar)
    ->Arg(1000)
    ->Arg(5000)
    ->Arg(20000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

/// Stock RRTstar with its vertex count exposed, so growth can stop at N vertices.
class CountingRrtStar : public ompl::geometric::RRTstar {
 public:
  using RRTstar::RRTstar;
  std::size_t vertices() const { return nn_ ? nn_->size() : 0; }
};

void BM_OmplRrtStarSE2(benchmark::State& state) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const auto n = static_cast<std::size_t>(state.range(0));
  const geometry::Scenario s = geometry::builtin_scenario("default");
  const PlannerParams p;
  auto checker = std::make_shared<const CollisionChecker>(s.map, p.clearance_m);
  for (auto _ : state) {
    const ob::SpaceInformationPtr si = make_se2_space_information(checker);
    auto pdef = make_problem(si, s.start, s.goal);
    auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
    objective->setCostThreshold(ob::Cost(0.0));  // Never satisfied: grow to N vertices.
    pdef->setOptimizationObjective(objective);
    CountingRrtStar planner(si);
    planner.setRange(p.max_extend_m);
    planner.setProblemDefinition(pdef);
    planner.setup();
    planner.solve(ob::PlannerTerminationCondition([&] { return planner.vertices() >= n; }));
    benchmark::DoNotOptimize(planner.vertices());
  }
  state.counters["nodes"] = static_cast<double>(n);
}
BENCHMARK(BM_OmplRrtStarSE2)
    ->Arg(1000)
    ->Arg(5000)
    ->Arg(20000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace
}  // namespace conav::planning
