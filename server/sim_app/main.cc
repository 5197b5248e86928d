// conav-sim: plan trees, run guidance trials and the seed's simulation study, offline.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "server/core/planning/plan_tree.h"
#include "server/sim_app/plan_command.h"
#include "server/sim_app/study_command.h"

int main(int argc, char** argv) {
  CLI::App app{"conav-sim: offline planning for human-robot co-navigation"};
  app.require_subcommand(1);
  conav::sim_app::PlanOptions plan_options;
  CLI::App* plan = conav::sim_app::add_plan_command(app, plan_options);
  conav::sim_app::StudyCommandOptions study_options;
  CLI::App* study = conav::sim_app::add_study_command(app, study_options);
  conav::sim_app::TrialCommandOptions trial_options;
  CLI::App* trial = conav::sim_app::add_trial_command(app, trial_options);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "conav-sim: error: %s (see --help)\n", e.what());
    return 2;
  }
  conav::planning::silence_planner_info_logs();
  try {
    if (plan->parsed()) return conav::sim_app::run_plan(plan_options);
    if (study->parsed()) return conav::sim_app::run_study_command(study_options);
    if (trial->parsed()) return conav::sim_app::run_trial_command(trial_options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav-sim: error: %s\n", e.what());
    return 2;
  }
  return 2;
}
