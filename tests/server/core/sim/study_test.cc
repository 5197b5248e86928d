#include "server/core/sim/study.h"

#include <gtest/gtest.h>

#include "server/core/planning/plan_tree.h"

namespace conav::sim {
namespace {

using guidance::GuidanceMode;

class StudyTest : public ::testing::Test {
 protected:
  void SetUp() override { planning::silence_planner_info_logs(); }
  StudyParams params = StudyParams::defaults();

  StudyResult run(GuidanceMode mode, std::size_t trials, unsigned threads, std::uint64_t seed,
                  ScenarioKind scenario = ScenarioKind::kRandom,
                  PilotKind pilot = PilotKind::kAgreeable) {
    StudyOptions o;
    o.mode = mode;
    o.trials = trials;
    o.threads = threads;
    o.seed = seed;
    o.scenario = scenario;
    o.pilot = pilot;
    return run_study(o, params);
  }
};

// The seed's headline (§IV-A), in small: the CLF alone collides with the dynamic obstacle in
// some trials; with the CBF, never.
TEST_F(StudyTest, ClfCollidesSometimesClfCbfNever) {
  const StudyResult clf = run(GuidanceMode::kClfOnly, 24, 2, 2024);
  const StudyResult cbf = run(GuidanceMode::kClfCbf, 24, 2, 2024);
  EXPECT_GT(clf.summary.collisions, 0u);
  EXPECT_LT(clf.summary.collisions, 24u);
  EXPECT_EQ(cbf.summary.collisions, 0u);
  EXPECT_GE(cbf.summary.reached_goal, 23u);
  EXPECT_GT(cbf.summary.min_clearance_m, 0.0);
  EXPECT_LT(clf.summary.min_clearance_m, 0.0);
  EXPECT_EQ(clf.summary.reached_goal + clf.summary.collisions + clf.summary.timeouts, 24u);
}

TEST_F(StudyTest, SameSeedSameResultsWhateverTheThreads) {
  const StudyResult one = run(GuidanceMode::kClfCbf, 6, 1, 9);
  const StudyResult two = run(GuidanceMode::kClfCbf, 6, 2, 9);
  const StudyResult three = run(GuidanceMode::kClfCbf, 6, 3, 9);
  ASSERT_EQ(one.trials.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    for (const StudyResult* other : {&two, &three}) {
      const TrialMetrics& a = one.trials[i].metrics;
      const TrialMetrics& b = other->trials[i].metrics;
      EXPECT_EQ(one.trials[i].seed, other->trials[i].seed);
      EXPECT_EQ(a.time_s, b.time_s);
      EXPECT_EQ(a.min_clearance_m, b.min_clearance_m);
      EXPECT_EQ(a.mean_force_n, b.mean_force_n);
      EXPECT_EQ(a.path_switches, b.path_switches);
    }
  }
  EXPECT_EQ(one.trials[0].seed, trial_seed(9, 0));
  EXPECT_NE(trial_seed(9, 0), trial_seed(9, 1));
}

TEST_F(StudyTest, TrapDirectNeverArrivesTheTreeAlwaysDoes) {
  const StudyResult direct = run(GuidanceMode::kDirect, 4, 2, 5, ScenarioKind::kTrap);
  const StudyResult tree = run(GuidanceMode::kClfCbf, 4, 2, 5, ScenarioKind::kTrap);
  EXPECT_EQ(direct.summary.reached_goal, 0u);
  EXPECT_EQ(tree.summary.reached_goal, 4u);
}

TEST_F(StudyTest, DisagreeingPilotsMostlyArriveOnNewPaths) {
  const StudyResult r =
      run(GuidanceMode::kClfCbf, 16, 2, 31, ScenarioKind::kDisagreement, PilotKind::kDisagreeing);
  EXPECT_EQ(r.summary.collisions, 0u);
  EXPECT_GE(r.summary.reached_goal, 8u);  // 66 % over 100 trials when measured.
  for (const TrialResult& t : r.trials) {
    if (t.metrics.reached_goal) {
      EXPECT_GE(t.metrics.path_switches, 1u) << "seed " << t.seed;
    }
  }
}

// The unicycle driven through the stylus (the loop the hardware runs), in small; the README
// has the 1,000-trial table. The point model's barrier cannot turn a unicycle; the
// look-ahead point's can.
TEST_F(StudyTest, TheLookaheadCbfKeepsTheUnicycleSafeWhereThePointModelDoesNot) {
  params.robot.kind = RobotKind::kUnicycle;
  params.guidance.cbf_model = guidance::CbfModel::kPoint;
  const StudyResult point = run(GuidanceMode::kClfCbf, 24, 2, 2024);
  params.guidance.cbf_model = guidance::CbfModel::kLookahead;
  const StudyResult lookahead = run(GuidanceMode::kClfCbf, 24, 2, 2024);
  EXPECT_GT(point.summary.collisions, 3u);  // 47 % over 1,000 trials when measured.
  EXPECT_EQ(lookahead.summary.collisions, 0u);
  EXPECT_GE(lookahead.summary.reached_goal, 23u);
  EXPECT_GT(lookahead.summary.min_clearance_m, 0.0);
}

TEST_F(StudyTest, TheShieldStopsAnAdversarialPilotFromDrivingIntoObstacles) {
  params.robot.kind = RobotKind::kUnicycle;
  params.guidance.cbf_model = guidance::CbfModel::kLookahead;
  const StudyResult off =
      run(GuidanceMode::kClfCbf, 16, 2, 2024, ScenarioKind::kRandom, PilotKind::kAdversarial);
  params.guidance.shield = true;
  const StudyResult on =
      run(GuidanceMode::kClfCbf, 16, 2, 2024, ScenarioKind::kRandom, PilotKind::kAdversarial);
  EXPECT_EQ(off.summary.collisions, 16u) << "it really drives at them";
  EXPECT_EQ(off.summary.shielded_steps, 0u);
  EXPECT_EQ(on.summary.collisions, 0u);  // 1 % over 1,000 trials, at the moving obstacle.
  EXPECT_GT(on.summary.shielded_steps, 1000u);
  for (const TrialResult& t : on.trials) {
    ASSERT_TRUE(t.metrics.shielded_steps.has_value());
    EXPECT_GT(*t.metrics.shielded_steps, 0u);
  }
}

TEST_F(StudyTest, SummaryCountsEachOutcome) {
  std::vector<TrialResult> trials(3);
  trials[0].metrics = {.reached_goal = true,
                       .time_s = 10.0,
                       .min_clearance_m = 0.3,
                       .path_switches = 1,
                       .mean_force_n = 1.0,
                       .shielded_steps = 4};
  trials[1].metrics = {.reached_goal = true,
                       .time_s = 20.0,
                       .min_clearance_m = 0.2,
                       .mean_force_n = 3.0,
                       .shielded_steps = std::nullopt};
  trials[2].metrics = {.collided = true,
                       .time_s = 4.0,
                       .min_clearance_m = -0.1,
                       .path_switches = 2,
                       .mean_force_n = 2.0,
                       .shielded_steps = 3};
  const StudySummary s = summarize(trials);
  EXPECT_EQ(s.reached_goal, 2u);
  EXPECT_EQ(s.collisions, 1u);
  EXPECT_EQ(s.shielded_steps, 7u);  // Trials without the shield count nothing.
  EXPECT_EQ(s.timeouts, 0u);
  EXPECT_DOUBLE_EQ(s.mean_time_to_goal_s, 15.0);
  EXPECT_DOUBLE_EQ(s.min_clearance_m, -0.1);
  EXPECT_EQ(s.path_switches, 3u);
  EXPECT_DOUBLE_EQ(s.mean_force_n, 2.0);
}

TEST_F(StudyTest, RejectsZeroThreads) {
  EXPECT_THROW(run(GuidanceMode::kClfCbf, 2, 0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace conav::sim
