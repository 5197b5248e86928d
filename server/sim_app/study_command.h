#pragma once

#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>

namespace conav::sim_app {

/// The robot, the safety options and the building shared by `study` and `trial`.
struct RobotOptions {
  std::string map_file;  ///< --map: a building (map YAML) instead of the random arena.
  std::string robot = "point";
  std::string cbf_model;  ///< Empty: "lookahead" for the unicycle, "point" for the point robot.
  std::string turn_cue;   ///< Empty: the config's; "seed" or "toward-safe-velocity".
  bool shield = false;
};

/// Options of `conav-sim study`.
struct StudyCommandOptions : RobotOptions {
  std::string mode = "clf-cbf";
  std::size_t trials = 50;
  std::uint64_t seed = 1;
  std::string scenario = "random";
  std::string pilot = "agreeable";
  std::string config;
  unsigned threads = 2;
  bool json = false;
  std::string trials_out;
  std::string svg_dir;
};

/// Options of `conav-sim trial`.
struct TrialCommandOptions : RobotOptions {
  std::uint64_t seed = 1;
  std::string mode = "clf-cbf";
  std::string pilot = "agreeable";
  std::string scenario;  ///< Empty: "disagreement" for a disagreeing pilot, else "random".
  std::string config;
  bool json = false;
  std::string svg;
};

CLI::App* add_study_command(CLI::App& app, StudyCommandOptions& options);
CLI::App* add_trial_command(CLI::App& app, TrialCommandOptions& options);

/// Runs the study and reports it. Returns the exit code (0).
/// @throws std::exception with a message for the user on bad input or unwritable files.
int run_study_command(const StudyCommandOptions& options);

/// Runs one trial and reports it. Returns 0 when the robot reached the goal, 1 otherwise.
int run_trial_command(const TrialCommandOptions& options);

}  // namespace conav::sim_app
