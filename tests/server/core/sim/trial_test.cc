#include "server/core/sim/trial.h"

#include <gtest/gtest.h>

#include "server/core/planning/plan_tree.h"

namespace conav::sim {
namespace {

using guidance::GuidanceMode;

class TrialTest : public ::testing::Test {
 protected:
  void SetUp() override { planning::silence_planner_info_logs(); }
  StudyParams params = StudyParams::defaults();
};

TEST_F(TrialTest, TheSeedsMethodReachesTheGoalSafely) {
  const TrialEnvironment env = make_environment(ScenarioKind::kRandom, 11, params);
  const TrialResult r = run_trial(env, GuidanceMode::kClfCbf, PilotKind::kAgreeable, params, true);
  EXPECT_TRUE(r.metrics.reached_goal);
  EXPECT_FALSE(r.metrics.collided);
  EXPECT_GT(r.metrics.min_clearance_m, 0.0);
  EXPECT_GT(r.metrics.time_s, 5.0);  // 8 m at most 1 m/s.
  EXPECT_LT(r.metrics.time_s, params.sim.time_limit_s);
  EXPECT_GT(r.metrics.mean_force_n, 0.0);
  // The trace ends at the goal and starts at the start.
  ASSERT_GT(r.trace.robot.size(), 10u);
  EXPECT_EQ(r.trace.robot.front(), env.scenario.start.position());
  EXPECT_LT((r.trace.robot.back() - env.scenario.goal.position()).norm(),
            params.guidance.goal_tolerance_m);
  EXPECT_FALSE(r.trace.forces.empty());
  EXPECT_EQ(r.trace.paths.front(), env.tree->start_node());
}

TEST_F(TrialTest, DirectCbfStopsInTheTrapWhereTheTreeGetsThrough) {
  for (std::uint64_t seed : {1u, 2u}) {
    const TrialEnvironment env = make_environment(ScenarioKind::kTrap, seed, params);
    const TrialResult direct = run_trial(env, GuidanceMode::kDirect, PilotKind::kAgreeable, params);
    EXPECT_TRUE(direct.metrics.timed_out);
    EXPECT_FALSE(direct.metrics.collided);
    const TrialResult tree = run_trial(env, GuidanceMode::kClfCbf, PilotKind::kAgreeable, params);
    EXPECT_TRUE(tree.metrics.reached_goal);
  }
}

TEST_F(TrialTest, ADisagreeingPilotSteersRoundAnUnknownObstacleAndIsOfferedANewPath) {
  // Seed 3 of the Fig. 6c-like scenario; the study test measures the rate over many.
  const TrialEnvironment env = make_environment(ScenarioKind::kDisagreement, 3, params);
  const TrialResult agree = run_trial(env, GuidanceMode::kClfCbf, PilotKind::kAgreeable, params);
  EXPECT_TRUE(agree.metrics.collided) << "the unknown obstacle really is on the path";
  const TrialResult dis =
      run_trial(env, GuidanceMode::kClfCbf, PilotKind::kDisagreeing, params, true);
  EXPECT_TRUE(dis.metrics.reached_goal);
  EXPECT_FALSE(dis.metrics.collided);
  EXPECT_GE(dis.metrics.path_switches, 1u);
  EXPECT_GE(dis.trace.paths.size(), 2u);
  EXPECT_GT(dis.metrics.peak_force_n, agree.metrics.mean_force_n) << "it worked against the force";
}

// The moving obstacle closing on a unicycle between static ones (`conav-sim study --robot
// unicycle --seed 6`'s one collision before the look-ahead CBF counted where the obstacle will
// be: trial seed 1340819867368418814, the QP infeasible for 1.23 s, a 2.3 mm graze; now at the
// goal, 0.219 m clear). Breaking it looks like: the look-ahead CBF blind to where the obstacle
// will be, with its old fallback (the speed limit dropped, then u = 0): the robot touches it.
TEST_F(TrialTest, AUnicycleGivesWayToTheMovingObstacleBeforeItIsPinned) {
  params.robot.kind = RobotKind::kUnicycle;
  params.guidance.cbf_model = guidance::CbfModel::kLookahead;
  const TrialEnvironment env =
      make_environment(ScenarioKind::kRandom, 1340819867368418814ULL, params);
  const TrialResult r = run_trial(env, GuidanceMode::kClfCbf, PilotKind::kAgreeable, params);
  EXPECT_FALSE(r.metrics.collided);
  EXPECT_GT(r.metrics.min_clearance_m, 0.0);
  EXPECT_TRUE(r.metrics.reached_goal);
}

TEST_F(TrialTest, RejectsInvalidParams) {
  const TrialEnvironment env = make_environment(ScenarioKind::kRandom, 1, params);
  StudyParams bad = params;
  bad.sim.dt_s = 0.2;  // k_f dt = 2: the pilot's Euler step would be unstable.
  EXPECT_THROW(run_trial(env, GuidanceMode::kClfCbf, PilotKind::kAgreeable, bad),
               std::invalid_argument);
}

}  // namespace
}  // namespace conav::sim
