#include "server/config/study_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace conav::config {
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::string& text) {
  try {
    parse_study_yaml(text, "study.yaml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(StudyConfigTest, TheDeployedFileIsExactlyTheBuiltInDefault) {
  const sim::StudyParams file =
      load_study_file(std::string(CONAV_SOURCE_DIR) + "/deploy/study.yaml");
  EXPECT_EQ(study_params_json(file), study_params_json(sim::StudyParams::defaults()));
}

TEST(StudyConfigTest, OverridesOnlyWhatItNames) {
  const sim::StudyParams p = parse_study_yaml(
      "guidance:\n  q: 7.5\n  use_obstacle_velocity: true\nplanner:\n  max_nodes: 900\n", "s.yaml");
  EXPECT_DOUBLE_EQ(p.guidance.cbf.q, 7.5);
  EXPECT_TRUE(p.guidance.cbf.use_obstacle_velocity);
  EXPECT_EQ(p.planner.max_nodes, 900u);
  EXPECT_DOUBLE_EQ(p.guidance.k_f, sim::StudyParams::defaults().guidance.k_f);
  EXPECT_EQ(parse_study_yaml("", "empty.yaml").planner.max_nodes, 2000u);
}

TEST(StudyConfigTest, WritesAFileThatReadsBackToTheSameValues) {
  sim::StudyParams p = sim::StudyParams::defaults();
  p.guidance.cbf.d_safe_m2 = 0.123456789;
  p.dynamic.enabled = false;
  p.arena.static_obstacles = 7;
  const sim::StudyParams back = parse_study_yaml(study_params_yaml(p), "round-trip");
  EXPECT_EQ(study_params_json(back), study_params_json(p));
}

TEST(StudyConfigTest, RejectsUnknownSectionsKeysAndMistypes) {
  EXPECT_THAT(error_of("guidence:\n  q: 1\n"),
              AllOf(HasSubstr("study.yaml"), HasSubstr("unknown section 'guidence'")));
  EXPECT_THAT(error_of("guidance:\n  qq: 1\n"), HasSubstr("unknown key 'qq' in guidance"));
  EXPECT_THAT(error_of("guidance:\n  q: fast\n"),
              HasSubstr("guidance.q must be a number, got 'fast'"));
  EXPECT_THAT(error_of("planner:\n  max_nodes: 1.5\n"),
              HasSubstr("planner.max_nodes must be a whole number"));
  EXPECT_THAT(error_of("planner:\n  max_nodes: -4\n"), HasSubstr("must not be negative"));
  EXPECT_THAT(error_of("dynamic_obstacle:\n  enabled: maybe\n"), HasSubstr("true or false"));
  EXPECT_THAT(error_of("guidance: 3\n"), HasSubstr("guidance must be a mapping"));
  EXPECT_THAT(error_of("- a\n"), HasSubstr("not a study file"));
  EXPECT_THAT(error_of("guidance: [1\n"), HasSubstr("not valid YAML"));
}

TEST(StudyConfigTest, RejectsValuesOutOfRange) {
  EXPECT_THAT(error_of("guidance:\n  k_f: -1\n"), HasSubstr("k_f must be > 0"));
  EXPECT_THAT(error_of("guidance:\n  q: .nan\n"), HasSubstr("q must be > 0"));
  EXPECT_THAT(error_of("sim:\n  dt_s: 0.5\n"), HasSubstr("k_f dt < 1"));
  EXPECT_THAT(error_of("sim:\n  robot_radius_m: 0.6\n"), HasSubstr("robot_radius_m"));
  EXPECT_THAT(error_of("arena:\n  min_radius_m: 1\n  max_radius_m: 0.5\n"),
              HasSubstr("min_radius_m"));
}

// Found by study_config_fuzz: a key that is not a plain name escaped as yaml-cpp's exception.
TEST(StudyConfigTest, RejectsKeysThatAreNotPlainNames) {
  EXPECT_THROW(parse_study_yaml("? [sim]\n: 1\n", "s.yaml"), std::invalid_argument);
  EXPECT_THROW(parse_study_yaml("sim:\n  {dt_s: 1}: 2\n", "s.yaml"), std::invalid_argument);
}

}  // namespace
}  // namespace conav::config
