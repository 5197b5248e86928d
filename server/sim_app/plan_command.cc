#include "server/sim_app/plan_command.h"

#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "server/config/map_yaml.h"
#include "server/config/pose_text.h"
#include "server/core/planning/plan_tree.h"
#include "server/report/plan_svg.h"
#include "server/report/svg_canvas.h"
#include "server/report/tree_json.h"

namespace conav::sim_app {

CLI::App* add_plan_command(CLI::App& app, PlanOptions& o) {
  CLI::App* plan =
      app.add_subcommand("plan", "Grow the RRT* tree from the goal on a scenario and report it");
  auto* scenario = plan->add_option("--scenario", o.scenario, "Built-in scenario: default, trap")
                       ->capture_default_str();
  plan->add_option("--map", o.map_file, "Map file (YAML) instead of a built-in scenario")
      ->excludes(scenario)
      ->check(CLI::ExistingFile);
  plan->add_option("--start", o.start, "Start pose x,y,theta (m, m, rad); default: the map's");
  plan->add_option("--goal", o.goal, "Goal pose x,y,theta (m, m, rad); default: the map's");
  plan->add_option("--seed", o.seed, "Planner seed")->capture_default_str();
  plan->add_option("--nodes", o.nodes, "Tree size to grow to once the start is connected")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{2}, std::size_t{10'000'000}));
  plan->add_option("--time-limit-s", o.time_limit_s, "Wall-clock planning budget (s)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  plan->add_option("--clearance-m", o.clearance_m, "Robot radius plus margin (m)")
      ->check(CLI::NonNegativeNumber);
  plan->add_flag("--json", o.json, "Print one JSON object instead of the summary");
  plan->add_option("--export-tree", o.export_tree, "Write the whole tree as JSON to this file");
  plan->add_option("--svg", o.svg, "Write a picture of the plan to this file");
  return plan;
}

namespace {

geometry::Scenario load_scenario(const PlanOptions& o) {
  geometry::Scenario s;
  if (o.map_file.empty()) {
    s = geometry::builtin_scenario(o.scenario);
  } else {
    config::MapDocument doc = config::load_map_file(o.map_file);
    s.name = doc.name.empty() ? o.map_file : doc.name;
    s.map = std::move(doc.map);
    if (doc.start) s.start = *doc.start;
    if (doc.goal) s.goal = *doc.goal;
    if (!doc.start && o.start.empty()) {
      throw std::invalid_argument(o.map_file +
                                  " has no start: add 'start: [x, y, theta]' or "
                                  "pass --start x,y,theta");
    }
    if (!doc.goal && o.goal.empty()) {
      throw std::invalid_argument(o.map_file +
                                  " has no goal: add 'goal: [x, y, theta]' or "
                                  "pass --goal x,y,theta");
    }
  }
  if (!o.start.empty()) s.start = config::parse_pose_text(o.start);
  if (!o.goal.empty()) s.goal = config::parse_pose_text(o.goal);
  return s;
}

}  // namespace

int run_plan(const PlanOptions& o) {
  const geometry::Scenario scenario = load_scenario(o);
  planning::PlannerParams params;
  params.seed = o.seed;
  params.max_nodes = o.nodes;
  params.max_time_s = o.time_limit_s;
  if (o.clearance_m) params.clearance_m = *o.clearance_m;

  const planning::PlanResult result = planning::plan_tree(scenario, params);
  const planning::PlannedTree& tree = *result.tree;
  const bool solved = result.status == planning::PlanStatus::kSolved;

  if (!o.export_tree.empty()) {
    report::write_file(o.export_tree, report::tree_json(scenario, params, tree).dump() + "\n");
  }
  if (!o.svg.empty()) {
    report::write_file(o.svg, report::plan_svg(scenario, tree, params.clearance_m));
  }

  if (o.json) {
    const nlohmann::json out{
        {"scenario", scenario.name},
        {"status", solved ? "solved" : "timeout"},
        {"nodes", tree.tree().size()},
        {"iterations", result.iterations},
        {"plan_time_s", result.plan_time_s},
        {"path_cost", tree.path_cost()},
        {"path_length_m", tree.path_length_m()},
        {"path_points", tree.path().size()},
        {"tree_memory_bytes", tree.memory_bytes()},
        {"params", report::planner_params_json(params)},
    };
    std::cout << out.dump() << '\n';
  } else {
    std::printf("conav-sim plan: scenario %s, seed %u\n", scenario.name.c_str(), params.seed);
    std::printf("  status       %s\n", solved ? "solved: the start is connected to the goal"
                                              : "timeout: the start was not connected");
    std::printf("  nodes        %zu (%zu samples)\n", tree.tree().size(), result.iterations);
    std::printf("  plan time    %.3f s\n", result.plan_time_s);
    if (solved) {
      std::printf("  path cost    %.3f\n", tree.path_cost());
      std::printf("  path length  %.3f m (%zu points)\n", tree.path_length_m(), tree.path().size());
    }
    std::printf("  tree memory  %.1f MB\n", static_cast<double>(tree.memory_bytes()) / 1e6);
    if (!o.export_tree.empty()) std::printf("  wrote %s\n", o.export_tree.c_str());
    if (!o.svg.empty()) std::printf("  wrote %s\n", o.svg.c_str());
  }
  return solved ? 0 : 1;
}

}  // namespace conav::sim_app
