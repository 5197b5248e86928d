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
    ->Arg(2000)
    ->Arg(5000)
    ->Arg(20000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

/// A finished tree as a store would keep it if it kept trees: every node's pose, parent and
/// edge cost, and its edge trajectory, as flat doubles.
std::vector<double> flatten(const PlannedTree& t) {
  std::vector<double> out;
  for (const TreeNode& n : t.tree().nodes()) {
    const double edge_cost = n.parent == kNoNode ? 0.0 : n.cost - t.tree().node(n.parent).cost;
    out.insert(out.end(), {n.pose.x, n.pose.y, n.pose.theta, static_cast<double>(n.parent),
                           edge_cost, static_cast<double>(n.edge.size())});
    for (const Pose2& q : n.edge) out.insert(out.end(), {q.x, q.y, q.theta});
  }
  return out;
}

/// Loading instead of regrowing (issue 12 asks which is cheaper): the bytes back into a Tree
/// (parents first, as Tree::add needs: rewiring leaves children with smaller ids) and a
/// PlannedTree (its edge index). Reading the bytes from the database is not counted.
void BM_LoadTree(benchmark::State& state) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  PlannerParams p;
  p.max_nodes = static_cast<std::size_t>(state.range(0));
  p.max_time_s = 600.0;
  const PlanResult planned = plan_tree(geometry::builtin_scenario("default"), p);
  const std::vector<double> flat = flatten(*planned.tree);
  for (auto _ : state) {
    struct Raw {
      Pose2 pose;
      NodeId parent;
      double cost;
      std::vector<Pose2> edge;
    };
    std::vector<Raw> raw;
    for (std::size_t i = 0; i < flat.size();) {
      Raw r{{flat[i], flat[i + 1], flat[i + 2]}, static_cast<NodeId>(flat[i + 3]), flat[i + 4], {}};
      const auto points = static_cast<std::size_t>(flat[i + 5]);
      i += 6;
      for (std::size_t k = 0; k < points; ++k, i += 3)
        r.edge.push_back({flat[i], flat[i + 1], flat[i + 2]});
      raw.push_back(std::move(r));
    }
    std::vector<std::vector<NodeId>> children(raw.size());
    for (NodeId id = 1; id < raw.size(); ++id) children[raw[id].parent].push_back(id);
    Tree tree(raw[0].pose);
    std::vector<NodeId> new_id(raw.size(), kNoNode), queue{0};
    new_id[0] = 0;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      for (const NodeId c : children[queue[q]]) {
        new_id[c] =
            tree.add(raw[c].pose, new_id[raw[c].parent], raw[c].cost, std::move(raw[c].edge));
        queue.push_back(c);
      }
    }
    PlannedTree loaded(std::move(tree), new_id[planned.tree->start_node()]);
    benchmark::DoNotOptimize(loaded.path_cost());
  }
  state.counters["stored_MB"] = static_cast<double>(flat.size() * sizeof(double)) / 1e6;
}
BENCHMARK(BM_LoadTree)->Arg(2000)->Arg(20000)->Unit(benchmark::kMillisecond)->Iterations(3);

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
