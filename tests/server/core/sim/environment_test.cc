#include "server/core/sim/environment.h"

#include <gtest/gtest.h>

#include "server/core/planning/plan_tree.h"

namespace conav::sim {
namespace {

class EnvironmentTest : public ::testing::Test {
 protected:
  void SetUp() override { planning::silence_planner_info_logs(); }
  StudyParams params = StudyParams::defaults();
};

TEST_F(EnvironmentTest, RandomEnvironmentsAreValidAndAsTheSeedDescribes) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const TrialEnvironment env = make_environment(ScenarioKind::kRandom, seed, params);
    const auto& s = env.scenario;
    ASSERT_EQ(s.map.obstacles.size(), 9u);
    EXPECT_NO_THROW(geometry::validate_scenario(s, params.planner.clearance_m));
    // Opposite sides.
    EXPECT_LE(s.start.x, s.map.bounds.x_min + params.arena.side_band_m);
    EXPECT_GE(s.goal.x, s.map.bounds.x_max - params.arena.side_band_m);
    // Non-overlapping statics, with the gap.
    for (std::size_t i = 0; i < s.map.obstacles.size(); ++i) {
      for (std::size_t j = i + 1; j < s.map.obstacles.size(); ++j) {
        const auto& a = s.map.obstacles[i];
        const auto& b = s.map.obstacles[j];
        EXPECT_GE((a.center - b.center).norm(), a.radius_m + b.radius_m + params.arena.min_gap_m);
      }
    }
    ASSERT_TRUE(env.tree && env.tree->has_path());
    // The dynamic obstacle starts clear of the statics and swings across the path.
    ASSERT_TRUE(env.dynamic.has_value());
    for (const auto& c : s.map.obstacles) {
      EXPECT_GT((env.dynamic->start_m - c.center).norm(), c.radius_m + env.dynamic->radius_m);
    }
    double closest = 1e9;
    for (const auto& p : env.tree->path()) {
      closest = std::min(
          closest, (p.position() - 0.5 * (env.dynamic->start_m + env.dynamic->swing_end())).norm());
    }
    EXPECT_LT(closest, 0.06) << "the swing's middle lies on the suggested path";
  }
}

TEST_F(EnvironmentTest, SameSeedSameEnvironment) {
  const TrialEnvironment a = make_environment(ScenarioKind::kRandom, 77, params);
  const TrialEnvironment b = make_environment(ScenarioKind::kRandom, 77, params);
  const TrialEnvironment c = make_environment(ScenarioKind::kRandom, 78, params);
  ASSERT_EQ(a.scenario.map.obstacles.size(), b.scenario.map.obstacles.size());
  for (std::size_t i = 0; i < a.scenario.map.obstacles.size(); ++i) {
    EXPECT_EQ(a.scenario.map.obstacles[i].center, b.scenario.map.obstacles[i].center);
  }
  EXPECT_EQ(a.tree->path(), b.tree->path());
  EXPECT_EQ(a.dynamic->start_m, b.dynamic->start_m);
  EXPECT_NE(a.scenario.start, c.scenario.start);
}

TEST_F(EnvironmentTest, TrapAndDisagreementScenarios) {
  const TrialEnvironment trap = make_environment(ScenarioKind::kTrap, 3, params);
  EXPECT_EQ(trap.scenario.name, "trap");
  EXPECT_FALSE(trap.dynamic.has_value());
  const TrialEnvironment dis = make_environment(ScenarioKind::kDisagreement, 3, params);
  EXPECT_FALSE(dis.dynamic.has_value());
  ASSERT_EQ(dis.unknown.size(), 1u);
  // On the suggested path.
  double closest = 1e9;
  for (const auto& p : dis.tree->path()) {
    closest = std::min(closest, (p.position() - dis.unknown[0].center).norm());
  }
  EXPECT_LT(closest, 0.06);
}

TEST_F(EnvironmentTest, AnImpossibleArenaIsReportedNotLooped) {
  params.arena.static_obstacles = 60;  // Cannot fit with 0.9 m gaps in 10 m x 10 m.
  EXPECT_THROW(make_environment(ScenarioKind::kRandom, 1, params), std::runtime_error);
  EXPECT_THROW(parse_scenario_kind("maze"), std::invalid_argument);
  EXPECT_EQ(parse_scenario_kind("trap"), ScenarioKind::kTrap);
}

}  // namespace
}  // namespace conav::sim
