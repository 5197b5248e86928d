#include "server/report/trial_svg.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "server/core/planning/plan_tree.h"

namespace conav::report {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

TEST(TrialSvgTest, DrawsTheTrialsParts) {
  planning::silence_planner_info_logs();
  sim::StudyParams params = sim::StudyParams::defaults();
  params.planner.max_nodes = 400;
  const sim::TrialEnvironment env = sim::make_environment(sim::ScenarioKind::kRandom, 4, params);
  const sim::TrialResult trial = sim::run_trial(env, guidance::GuidanceMode::kClfCbf,
                                                sim::PilotKind::kAgreeable, params, true);
  const std::string svg = trial_svg(env, trial, params);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_THAT(svg, HasSubstr("#2ca02c"));                   // The robot's trajectory.
  EXPECT_THAT(svg, HasSubstr("#ff7f0e"));                   // The dynamic obstacle and its swing.
  EXPECT_THAT(svg, HasSubstr("#9467bd"));                   // Force arrows.
  EXPECT_THAT(svg, HasSubstr("stroke-dasharray=\"9,5\""));  // The suggested path.
  EXPECT_THAT(svg, HasSubstr(trial.metrics.reached_goal ? "reached the goal" : "timed out"));
  EXPECT_THAT(svg, Not(HasSubstr("#8c564b")));  // No obstacle only the pilot sees here.
}

}  // namespace
}  // namespace conav::report
