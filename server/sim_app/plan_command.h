#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

namespace conav::sim_app {

/// Options of `conav-sim plan`.
struct PlanOptions {
  std::string scenario = "default";
  std::string map_file;
  std::string start;  ///< "x,y,theta"; empty: the scenario's own.
  std::string goal;
  std::uint32_t seed = 1;
  std::size_t nodes = 5000;
  double time_limit_s = 30.0;
  std::optional<double> clearance_m;
  bool json = false;
  std::string export_tree;
  std::string svg;
};

/// Registers `plan` on `app`; the options live in `options`.
CLI::App* add_plan_command(CLI::App& app, PlanOptions& options);

/// Plans and reports. Returns the exit code: 0 with a path, 1 without one.
/// @throws std::exception with a message for the user on bad input or unwritable files.
int run_plan(const PlanOptions& options);

}  // namespace conav::sim_app
