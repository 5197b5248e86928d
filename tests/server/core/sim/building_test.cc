// The study in a building: deploy/maps/office.yaml with deploy/study-office.yaml's constants,
// trials drawn in its free space, the CBF seeing its wall cells.
#include <gtest/gtest.h>

#include "server/config/map_yaml.h"
#include "server/config/study_config.h"
#include "server/core/geometry/distance_field.h"
#include "server/core/planning/plan_tree.h"
#include "server/core/sim/environment.h"
#include "server/core/sim/study.h"

namespace conav::sim {
namespace {

using guidance::GuidanceMode;

class BuildingTest : public ::testing::Test {
 protected:
  void SetUp() override {
    planning::silence_planner_info_logs();
    params = config::load_study_file(CONAV_SOURCE_DIR "/deploy/study-office.yaml");
    params.building = std::make_shared<const geometry::Map>(
        config::load_map_file(CONAV_SOURCE_DIR "/deploy/maps/office.yaml").map);
    validate(params);
  }
  StudyResult run(GuidanceMode mode, std::size_t trials, std::uint64_t seed) {
    StudyOptions o;
    o.mode = mode;
    o.trials = trials;
    o.threads = 2;
    o.seed = seed;
    return run_study(o, params);
  }
  StudyParams params;
};

TEST_F(BuildingTest, TripsRunBetweenFreePlacesAtLeastFiveMetresApartAndTheSwingMissesTheWalls) {
  const geometry::DistanceField& walls = *params.building->grid;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const TrialEnvironment env = make_environment(ScenarioKind::kRandom, seed, params);
    const geometry::Scenario& s = env.scenario;
    ASSERT_TRUE(s.map.grid) << "the building's walls are the trial's";
    EXPECT_GE((s.goal.position() - s.start.position()).norm(), kMinBuildingTripM);
    EXPECT_GE(walls.clearance_m(s.start.position()), params.planner.clearance_m);
    EXPECT_GE(walls.clearance_m(s.goal.position()), params.planner.clearance_m);
    ASSERT_TRUE(env.tree && env.tree->has_path());
    ASSERT_TRUE(env.dynamic);
    for (int i = 0; i <= 20; ++i) {
      const Eigen::Vector2d q =
          env.dynamic->start_m + (i / 20.0) * (env.dynamic->swing_end() - env.dynamic->start_m);
      EXPECT_GE(walls.clearance_m(q), env.dynamic->radius_m) << "seed " << seed;
    }
  }
  EXPECT_THROW(make_environment(ScenarioKind::kTrap, 1, params), std::invalid_argument);
}

// Breaking it looks like: the trial's CBF blind to the wall cells (clf-cbf collides as clf
// does), or the collision check blind to them (neither ever collides). Not the safety figure:
// over 100 trials clf-cbf still collides in 3 (docs/maps.md, "The study in buildings").
TEST_F(BuildingTest, TheCbfKeepsTheRobotOffWallsAndPeopleWhereTheClfAloneHitsThem) {
  const StudyResult clf = run(GuidanceMode::kClfOnly, 8, 777);
  const StudyResult cbf = run(GuidanceMode::kClfCbf, 8, 777);
  EXPECT_GT(clf.summary.collisions, 0u);
  EXPECT_EQ(cbf.summary.collisions, 0u);
  EXPECT_GE(cbf.summary.reached_goal, 7u);
  EXPECT_GT(cbf.summary.min_clearance_m, 0.0);
}

}  // namespace
}  // namespace conav::sim
