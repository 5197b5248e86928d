// Runs the real conav-sim study and trial commands.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/integration/process.h"

namespace conav::testing {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

const std::string kSim = CONAV_SIM_PATH;

std::vector<json> read_lines(const std::string& path) {
  std::vector<json> out;
  std::istringstream in(read_text(path));
  for (std::string line; std::getline(in, line);) out.push_back(json::parse(line));
  return out;
}

TEST(ConavSimStudyTest, JsonSummaryAndTrialLinesAgree) {
  const std::string lines = temp_path("trials.jsonl");
  const ProcessResult r = run_process(kSim +
                                      " study --mode clf --trials 6 --seed 3 --json "
                                      "--trials-out " +
                                      lines);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json s = json::parse(r.out);
  for (const char* key : {"mode", "scenario", "trials", "reached_goal", "collisions", "timeouts",
                          "mean_time_to_goal_s", "min_clearance_m", "path_switches", "mean_force_n",
                          "wall_time_s", "params"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  EXPECT_EQ(s["mode"], "clf");
  EXPECT_EQ(s["trials"], 6);
  EXPECT_EQ(s["reached_goal"].get<int>() + s["collisions"].get<int>() + s["timeouts"].get<int>(),
            6);
  EXPECT_DOUBLE_EQ(s["params"]["guidance"]["k_f"].get<double>(), 10.0);
  const std::vector<json> trials = read_lines(lines);
  std::remove(lines.c_str());
  ASSERT_EQ(trials.size(), 6u);
  int collisions = 0;
  double min_clearance = 1e9;
  for (const json& t : trials) {
    ASSERT_TRUE(t.contains("seed"));
    collisions += t["collided"].get<bool>() ? 1 : 0;
    min_clearance = std::min(min_clearance, t["min_clearance_m"].get<double>());
  }
  EXPECT_EQ(collisions, s["collisions"].get<int>());
  EXPECT_DOUBLE_EQ(min_clearance, s["min_clearance_m"].get<double>());
}

TEST(ConavSimStudyTest, ThreadsDoNotChangeResults) {
  const std::string one = temp_path("one.jsonl"), two = temp_path("two.jsonl");
  ASSERT_EQ(run_process(kSim + " study --trials 4 --seed 12 --threads 1 --json --trials-out " + one)
                .exit_code,
            0);
  ASSERT_EQ(run_process(kSim + " study --trials 4 --seed 12 --threads 2 --json --trials-out " + two)
                .exit_code,
            0);
  EXPECT_EQ(read_text(one), read_text(two));
  EXPECT_FALSE(read_text(one).empty());
  std::remove(one.c_str());
  std::remove(two.c_str());
}

// The study in a building (--map): the same trials whatever the threads, the building named
// in the summary, its walls under the figures.
TEST(ConavSimStudyTest, InABuildingThreadsDoNotChangeResultsAndTheFiguresShowTheWalls) {
  const std::string flags =
      " study --map " CONAV_SOURCE_DIR "/deploy/maps/office.yaml --config " CONAV_SOURCE_DIR
      "/deploy/study-office.yaml --trials 4 --seed 5 --json";
  const std::string one = temp_path("office1.jsonl"), two = temp_path("office2.jsonl");
  const std::string figures = temp_path("office-figures");
  const ProcessResult a =
      run_process(kSim + flags + " --threads 1 --trials-out " + one + " --svg-dir " + figures);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(run_process(kSim + flags + " --threads 2 --trials-out " + two).exit_code, 0);
  EXPECT_EQ(read_text(one), read_text(two)) << "byte for byte";
  EXPECT_EQ(read_lines(one).size(), 4u);
  const json s = json::parse(a.out);
  EXPECT_THAT(s["building"].get<std::string>(), HasSubstr("office.yaml"));
  EXPECT_EQ(s["params"]["guidance"]["robot_radius_m"], 0.2);
  EXPECT_THAT(read_text(figures + "/trial-0.svg"), HasSubstr("data:image/png;base64,"));
  const ProcessResult trap = run_process(kSim + flags + " --scenario trap");
  EXPECT_EQ(trap.exit_code, 2);
  EXPECT_THAT(trap.err, HasSubstr("random scenario only"));
}

TEST(ConavSimStudyTest, ATrialReproducesItsStudyLineAndDrawsIt) {
  const std::string lines = temp_path("trials.jsonl");
  ASSERT_EQ(
      run_process(kSim + " study --trials 2 --seed 40 --json --trials-out " + lines).exit_code, 0);
  const json line = read_lines(lines)[1];
  std::remove(lines.c_str());
  const std::string svg = temp_path("trial.svg");
  const ProcessResult r =
      run_process(kSim + " trial --json --seed " +
                  std::to_string(line["seed"].get<std::uint64_t>()) + " --svg " + svg);
  ASSERT_EQ(r.exit_code, line["reached_goal"].get<bool>() ? 0 : 1) << r.err;
  const json t = json::parse(r.out);
  EXPECT_EQ(t["time_s"], line["time_s"]);
  EXPECT_EQ(t["min_clearance_m"], line["min_clearance_m"]);
  EXPECT_EQ(t["path_switches"], line["path_switches"]);
  const std::string text = read_text(svg);
  std::remove(svg.c_str());
  EXPECT_EQ(text.rfind("<svg", 0), 0u);
  EXPECT_THAT(text, HasSubstr("#ff7f0e"));  // The dynamic obstacle is drawn.
}

TEST(ConavSimStudyTest, TableOnATerminalAndFiguresInADirectory) {
  const std::string dir = temp_path("figures");
  const ProcessResult r = run_process(kSim + " study --trials 2 --seed 5 --svg-dir " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, AllOf(HasSubstr("reached the goal"), HasSubstr("collisions"),
                           HasSubstr("min clearance")));
  EXPECT_TRUE(std::filesystem::exists(dir + "/trial-0.svg"));
  std::filesystem::remove_all(dir);
}

TEST(ConavSimStudyTest, UsesAConfigFile) {
  const std::string config = temp_path("study.yaml");
  std::ofstream(config) << "guidance:\n  q: 2.5\nplanner:\n  max_nodes: 600\n";
  const ProcessResult r = run_process(kSim + " study --trials 1 --json --config " + config);
  std::remove(config.c_str());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json s = json::parse(r.out);
  EXPECT_DOUBLE_EQ(s["params"]["guidance"]["q"].get<double>(), 2.5);
  EXPECT_EQ(s["params"]["planner"]["max_nodes"], 600);
}

void expect_clean_failure(const std::string& args, const std::string& expected) {
  const ProcessResult r = run_process(kSim + " " + args);
  EXPECT_EQ(r.exit_code, 2) << args;
  EXPECT_THAT(r.err, HasSubstr(expected)) << args;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
  EXPECT_TRUE(r.out.empty()) << args;
}

TEST(ConavSimStudyTest, BadInputGetsOneLineAndExitTwo) {
  const std::string config = temp_path("bad.yaml");
  std::ofstream(config) << "guidance:\n  k_f: -3\n";
  expect_clean_failure("study --mode cbf", "unknown guidance mode 'cbf'");
  expect_clean_failure("study --scenario maze", "unknown study scenario 'maze'");
  expect_clean_failure("study --pilot lazy", "unknown pilot 'lazy'");
  expect_clean_failure("study --trials 0", "--trials");
  expect_clean_failure("study --threads 0", "--threads");
  expect_clean_failure("study --config " + config, "k_f must be > 0");
  expect_clean_failure("study --trials 1 --trials-out /nonexistent/dir/t.jsonl", "cannot write");
  expect_clean_failure("trial --mode nope", "unknown guidance mode");
  std::remove(config.c_str());
}

}  // namespace
}  // namespace conav::testing

namespace conav::testing {
namespace {

// The shielded adversarial claim ("0 collisions in 1,000", docs/unicycle-and-shield.md) at CI
// size: 200 trials of the pilot who drives at the nearest obstacle, on a seed the shield was
// never tuned on (its tuning used 424242). tests/benchmarks/shield_study.sh runs the 1,000 on
// both seeds. Breaking it looks like: any collision.
TEST(ConavSimStudyTest, TheShieldKeepsTwoHundredAdversarialTrialsOnAnUntunedSeedClear) {
  const ProcessResult r =
      run_process(kSim +
                  " study --robot unicycle --pilot adversarial --shield --trials 200 --seed "
                  "20261217 --threads 2 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json s = json::parse(r.out);
  EXPECT_EQ(s["trials"], 200);
  EXPECT_EQ(s["collisions"], 0) << s.dump();
  EXPECT_GT(s["min_clearance_m"].get<double>(), 0.0);
  std::fprintf(stderr,
               "shielded adversarial, 200 trials, seed 20261217: %d collisions, min "
               "clearance %.3f m\n",
               s["collisions"].get<int>(), s["min_clearance_m"].get<double>());
}

// The study's per-trial results are pinned: speed-ups of the planner or the guidance must not
// change one bit (trees regrown from stored parameters must come out the same). The golden
// file was written by conav-sim at 1415de3 (before any speed-up); a change that means to alter
// results replaces it and says why.
TEST(ConavSimStudyTest, TrialResultsAreBitForBitThoseOfTheGoldenRun) {
  const std::string out = temp_path("golden-check.jsonl");
  ASSERT_EQ(run_process(kSim + " study --mode clf-cbf --trials 6 --seed 424242 --trials-out " + out)
                .exit_code,
            0);
  EXPECT_EQ(
      read_text(out),
      read_text(CONAV_SOURCE_DIR "/tests/integration/golden/study-clf-cbf-seed424242-6.jsonl"));
}

// The same for the unicycle (look-ahead CBF, stylus pilot) and for the shield against the
// adversarial pilot: a change to the unicycle's guidance, its stylus or the shield that alters
// a trial shows here. The golden files were written by conav-sim at 44657a9 (before issue
// 26's changes, which leave them byte for byte) and replaced when the look-ahead CBF began to
// count where a moving obstacle will be and to fall back on the least violating reachable
// command (issue 21, item 4: the unicycle's trials and the adversarial runs' forces change;
// the shielded runs' trajectories do not); a change that means to alter results replaces them
// and says why.
TEST(ConavSimStudyTest, UnicycleAndShieldTrialsAreBitForBitThoseOfTheGoldenRuns) {
  for (const auto& [flags, golden] : std::vector<std::pair<std::string, std::string>>{
           {"--robot unicycle", "study-unicycle-seed424242-6.jsonl"},
           {"--robot unicycle --pilot adversarial --shield",
            "study-unicycle-adversarial-shield-seed424242-6.jsonl"}}) {
    const std::string out = temp_path("golden-check.jsonl");
    ASSERT_EQ(
        run_process(kSim + " study " + flags + " --trials 6 --seed 424242 --trials-out " + out)
            .exit_code,
        0)
        << flags;
    EXPECT_EQ(read_text(out), read_text(CONAV_SOURCE_DIR "/tests/integration/golden/" + golden))
        << flags;
  }
}

}  // namespace
}  // namespace conav::testing
