#include "server/sim_app/study_command.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "server/config/map_yaml.h"
#include "server/config/study_config.h"
#include "server/core/sim/study.h"
#include "server/report/study_json.h"
#include "server/report/svg_canvas.h"
#include "server/report/trial_svg.h"

namespace conav::sim_app {

namespace {

void add_robot_options(CLI::App* c, RobotOptions& o) {
  c->add_option("--robot", o.robot,
                "point (x' = u, the seed's) or unicycle (speed, turn-rate and acceleration "
                "limits, driven through the stylus)")
      ->capture_default_str();
  c->add_option("--cbf-model", o.cbf_model,
                "point or lookahead (the unicycle's look-ahead point); default: lookahead for "
                "the unicycle, point for the point robot");
  c->add_option("--turn-cue", o.turn_cue,
                "seed (F_omega of seed §IV-B) or toward-safe-velocity; default: the config's");
  c->add_flag("--shield", o.shield,
              "The safety shield: the CBF filters the pilot's command before it drives");
  c->add_option("--map", o.map_file,
                "Run the random trials in this building (a map YAML, e.g. a map_server map): "
                "starts and goals in its free space at least 5 m apart")
      ->check(CLI::ExistingFile);
}

}  // namespace

CLI::App* add_study_command(CLI::App& app, StudyCommandOptions& o) {
  CLI::App* c = app.add_subcommand(
      "study", "Run the seed's simulation study: N random trials of one guidance mode");
  c->add_option("--mode", o.mode, "direct, clf (RRT* + CLF only, eq. 11), clf-cbf (eq. 9)")
      ->capture_default_str();
  c->add_option("--trials", o.trials, "Number of trials")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{1}, std::size_t{1'000'000}));
  c->add_option("--seed", o.seed, "Study seed (trial i uses a seed mixed from it and i)")
      ->capture_default_str();
  c->add_option("--scenario", o.scenario, "random, trap or disagreement")->capture_default_str();
  c->add_option("--pilot", o.pilot, "agreeable, disagreeing or adversarial")->capture_default_str();
  add_robot_options(c, o);
  c->add_option("--config", o.config, "Study constants (YAML); default: the built-in set")
      ->check(CLI::ExistingFile);
  c->add_option("--threads", o.threads, "Worker threads")
      ->capture_default_str()
      ->check(CLI::Range(1u, 256u));
  c->add_flag("--json", o.json, "Print one JSON object instead of the table");
  c->add_option("--trials-out", o.trials_out, "Write one JSON line per trial to this file");
  c->add_option("--svg-dir", o.svg_dir,
                "Write figures of trial 0 and of every trial that missed the goal here");
  return c;
}

CLI::App* add_trial_command(CLI::App& app, TrialCommandOptions& o) {
  CLI::App* c = app.add_subcommand("trial", "Run and draw one trial (seed Fig. 5 and 6)");
  c->add_option("--seed", o.seed, "The trial's seed (as in a --trials-out line)")
      ->capture_default_str();
  c->add_option("--mode", o.mode, "direct, clf or clf-cbf")->capture_default_str();
  c->add_option("--pilot", o.pilot, "agreeable, disagreeing or adversarial")->capture_default_str();
  add_robot_options(c, o);
  c->add_option("--scenario", o.scenario,
                "random, trap or disagreement; default: disagreement for a disagreeing pilot, "
                "else random");
  c->add_option("--config", o.config, "Study constants (YAML)")->check(CLI::ExistingFile);
  c->add_flag("--json", o.json, "Print the trial's metrics as JSON");
  c->add_option("--svg", o.svg, "Write the trial's figure to this file");
  return c;
}

namespace {

/// The study constants of --config with the robot options applied.
sim::StudyParams load_params(const std::string& config, const RobotOptions& r) {
  sim::StudyParams p =
      config.empty() ? sim::StudyParams::defaults() : config::load_study_file(config);
  p.robot.kind = sim::parse_robot_kind(r.robot);
  p.guidance.cbf_model = !r.cbf_model.empty() ? guidance::parse_cbf_model(r.cbf_model)
                         : p.robot.kind == sim::RobotKind::kUnicycle
                             ? guidance::CbfModel::kLookahead
                             : guidance::CbfModel::kPoint;
  if (r.turn_cue == "seed") {
    p.guidance.turn_toward_safe_velocity = false;
  } else if (r.turn_cue == "toward-safe-velocity") {
    p.guidance.turn_toward_safe_velocity = true;
  } else if (!r.turn_cue.empty()) {
    throw std::invalid_argument("unknown turn cue '" + r.turn_cue +
                                "'; cues are: seed, toward-safe-velocity");
  }
  if (r.shield) p.guidance.shield = true;
  if (!r.map_file.empty()) {
    p.building = std::make_shared<const geometry::Map>(config::load_map_file(r.map_file).map);
  }
  sim::validate(p);
  return p;
}

/// A building's trials are trips between random places: the trap and the disagreement are
/// the arena's.
void refuse_building_scenario(const sim::StudyParams& params, sim::ScenarioKind scenario) {
  if (params.building && scenario != sim::ScenarioKind::kRandom) {
    throw std::invalid_argument("--map takes the random scenario only, not '" +
                                std::string(sim::to_string(scenario)) + "'");
  }
}

/// A progress bar on the terminal, for people; nothing when stderr is not a terminal.
class ProgressBar {
 public:
  explicit ProgressBar(std::size_t total) : total_(total), enabled_(::isatty(2) == 1) {}
  void update(std::size_t done) {
    if (!enabled_) return;
    const int width = 40;
    const int filled = static_cast<int>(width * done / total_);
    std::fprintf(stderr, "\r[%.*s%*s] %zu/%zu", filled, "########################################",
                 width - filled, "", done, total_);
    if (done == total_) std::fputc('\n', stderr);
    std::fflush(stderr);
  }

 private:
  std::size_t total_;
  bool enabled_;
};

void print_table(const sim::StudyOptions& o, const sim::StudySummary& s,
                 const sim::StudyParams& p) {
  const double n = static_cast<double>(s.trials);
  std::printf("conav-sim study: mode %s, scenario %s, pilot %s, seed %llu\n",
              std::string(guidance::to_string(o.mode)).c_str(),
              std::string(sim::to_string(o.scenario)).c_str(),
              std::string(sim::to_string(o.pilot)).c_str(),
              static_cast<unsigned long long>(o.seed));
  if (p.building) std::printf("  building: %s\n", o.building_name.c_str());
  std::printf("  robot %s, CBF model %s, turn cue %s, shield %s\n",
              std::string(sim::to_string(p.robot.kind)).c_str(),
              std::string(guidance::to_string(p.guidance.cbf_model)).c_str(),
              p.guidance.turn_toward_safe_velocity ? "toward-safe-velocity" : "seed",
              p.guidance.shield ? "on" : "off");
  std::printf("  trials              %zu\n", s.trials);
  std::printf("  reached the goal    %zu (%.1f %%)\n", s.reached_goal, 100.0 * s.reached_goal / n);
  std::printf("  collisions          %zu (%.1f %%)\n", s.collisions, 100.0 * s.collisions / n);
  std::printf("  timeouts            %zu (%.1f %%)\n", s.timeouts, 100.0 * s.timeouts / n);
  std::printf("  mean time to goal   %.2f s\n", s.mean_time_to_goal_s);
  std::printf("  min clearance       %.3f m\n", s.min_clearance_m);
  std::printf("  new paths offered   %zu\n", s.path_switches);
  std::printf("  mean |F|            %.3f N\n", s.mean_force_n);
  if (p.guidance.shield) std::printf("  shielded steps      %zu\n", s.shielded_steps);
  std::printf("  wall time           %.1f s on %u thread(s)\n", s.wall_time_s, o.threads);
}

void write_trial_svg(const std::string& path, sim::ScenarioKind scenario,
                     guidance::GuidanceMode mode, sim::PilotKind pilot, std::uint64_t seed,
                     const sim::StudyParams& params) {
  const sim::TrialEnvironment env = sim::make_environment(scenario, seed, params);
  const sim::TrialResult trial = sim::run_trial(env, mode, pilot, params, true);
  report::write_file(path, report::trial_svg(env, trial, params));
}

}  // namespace

int run_study_command(const StudyCommandOptions& c) {
  sim::StudyOptions o;
  o.mode = guidance::parse_guidance_mode(c.mode);
  o.scenario = sim::parse_scenario_kind(c.scenario);
  o.pilot = sim::parse_pilot_kind(c.pilot);
  o.trials = c.trials;
  o.seed = c.seed;
  o.threads = c.threads;
  o.building_name = c.map_file;
  const sim::StudyParams params = load_params(c.config, c);
  refuse_building_scenario(params, o.scenario);
  std::ofstream trials_out;
  if (!c.trials_out.empty()) {
    trials_out.open(c.trials_out);
    if (!trials_out) throw std::runtime_error("cannot write " + c.trials_out);
  }
  if (!c.svg_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(c.svg_dir, ec);
    if (ec) throw std::runtime_error("cannot create " + c.svg_dir + ": " + ec.message());
  }

  ProgressBar bar(o.trials);
  const sim::StudyResult result = sim::run_study(
      o, params,
      c.json ? std::function<void(std::size_t)>{} : [&](std::size_t done) { bar.update(done); });
  if (trials_out.is_open()) {
    for (const sim::TrialResult& t : result.trials)
      trials_out << report::trial_json(t).dump() << '\n';
    if (!trials_out.flush()) throw std::runtime_error("cannot write " + c.trials_out);
  }
  if (!c.svg_dir.empty()) {
    for (std::size_t i = 0; i < result.trials.size(); ++i) {
      if (i != 0 && result.trials[i].metrics.reached_goal) continue;
      write_trial_svg(c.svg_dir + "/trial-" + std::to_string(i) + ".svg", o.scenario, o.mode,
                      o.pilot, result.trials[i].seed, params);
    }
  }
  if (c.json) {
    std::cout << report::study_json(o, result.summary, params).dump() << '\n';
  } else {
    print_table(o, result.summary, params);
  }
  return 0;
}

int run_trial_command(const TrialCommandOptions& c) {
  const guidance::GuidanceMode mode = guidance::parse_guidance_mode(c.mode);
  const sim::PilotKind pilot = sim::parse_pilot_kind(c.pilot);
  const sim::ScenarioKind scenario = !c.scenario.empty() ? sim::parse_scenario_kind(c.scenario)
                                     : pilot == sim::PilotKind::kDisagreeing
                                         ? sim::ScenarioKind::kDisagreement
                                         : sim::ScenarioKind::kRandom;
  const sim::StudyParams params = load_params(c.config, c);
  refuse_building_scenario(params, scenario);
  const sim::TrialEnvironment env = sim::make_environment(scenario, c.seed, params);
  const sim::TrialResult trial = sim::run_trial(env, mode, pilot, params, !c.svg.empty());
  if (!c.svg.empty()) report::write_file(c.svg, report::trial_svg(env, trial, params));
  const sim::TrialMetrics& m = trial.metrics;
  if (c.json) {
    nlohmann::json j = report::trial_json(trial);
    j["mode"] = std::string(guidance::to_string(mode));
    j["pilot"] = std::string(sim::to_string(pilot));
    j["scenario"] = std::string(sim::to_string(scenario));
    std::cout << j.dump() << '\n';
  } else {
    std::printf("conav-sim trial: seed %llu, mode %s, pilot %s, scenario %s\n",
                static_cast<unsigned long long>(c.seed), c.mode.c_str(), c.pilot.c_str(),
                std::string(sim::to_string(scenario)).c_str());
    std::printf("  outcome           %s at t = %.2f s\n",
                m.reached_goal ? "reached the goal"
                : m.collided   ? "collision"
                               : "timed out",
                m.time_s);
    std::printf("  min clearance     %.3f m\n", m.min_clearance_m);
    std::printf("  min barrier h     %.3f m^2\n", m.min_barrier_m2);
    std::printf("  new paths offered %zu\n", m.path_switches);
    std::printf("  mean / peak |F|   %.3f / %.3f N\n", m.mean_force_n, m.peak_force_n);
    if (m.shielded_steps) std::printf("  shielded steps    %zu\n", *m.shielded_steps);
    if (!c.svg.empty()) std::printf("  wrote %s\n", c.svg.c_str());
  }
  return m.reached_goal ? 0 : 1;
}

}  // namespace conav::sim_app
