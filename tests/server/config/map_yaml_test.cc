#include "server/config/map_yaml.h"

#include <cstdio>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace conav::config {
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::string& text) {
  try {
    parse_map_yaml(text, "room.yaml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(MapYamlTest, ParsesAFullMapDocument) {
  const MapDocument doc = parse_map_yaml(R"(
name: lab
bounds: [0, 0, 8, 6]
obstacles:
  - {x: 2.0, y: 3.0, r: 0.5}
  - {x: 5, y: 1.5, r: 0.25}
start: [1, 1, 0]
goal: [7, 5, 1.57]
)",
                                         "lab.yaml");
  EXPECT_EQ(doc.name, "lab");
  EXPECT_DOUBLE_EQ(doc.map.bounds.x_max, 8.0);
  EXPECT_DOUBLE_EQ(doc.map.bounds.y_max, 6.0);
  ASSERT_EQ(doc.map.obstacles.size(), 2u);
  EXPECT_DOUBLE_EQ(doc.map.obstacles[1].center.x(), 5.0);
  EXPECT_DOUBLE_EQ(doc.map.obstacles[1].radius_m, 0.25);
  ASSERT_TRUE(doc.start && doc.goal);
  EXPECT_DOUBLE_EQ(doc.goal->theta, 1.57);
}

TEST(MapYamlTest, StartGoalAndObstaclesAreOptional) {
  const MapDocument doc = parse_map_yaml("bounds: [0, 0, 1, 1]\n", "m.yaml");
  EXPECT_TRUE(doc.map.obstacles.empty());
  EXPECT_FALSE(doc.start.has_value());
  EXPECT_FALSE(doc.goal.has_value());
}

TEST(MapYamlTest, RejectsTextThatIsNotAMap) {
  EXPECT_THAT(error_of("just a string"),
              AllOf(HasSubstr("room.yaml"), HasSubstr("not a conav map")));
  EXPECT_THAT(error_of("- 1\n- 2\n"), HasSubstr("not a conav map"));
  EXPECT_THAT(error_of("obstacles: []\n"), HasSubstr("not a conav map"));
  EXPECT_THAT(error_of(""), HasSubstr("not a conav map"));
}

TEST(MapYamlTest, RejectsInvalidYaml) {
  EXPECT_THAT(error_of("bounds: [0, 0, 1\n"), HasSubstr("not valid YAML"));
}

TEST(MapYamlTest, RejectsMistypedFields) {
  EXPECT_THAT(error_of("bounds: [0, 0, 1]\n"), HasSubstr("bounds must be a list of 4 numbers"));
  EXPECT_THAT(error_of("bounds: [0, 0, a, 1]\n"), HasSubstr("bounds[2] must be a number, got 'a'"));
  EXPECT_THAT(error_of("bounds: [0, 0, 1, 1]\nobstacles: {x: 1}\n"),
              HasSubstr("obstacles must be a list"));
  EXPECT_THAT(error_of("bounds: [0, 0, 1, 1]\nobstacles: [{x: 1, y: 1}]\n"),
              HasSubstr("obstacles[0] must be a mapping {x: m, y: m, r: m}"));
  EXPECT_THAT(error_of("bounds: [0, 0, 1, 1]\nstart: [0, 0]\n"),
              HasSubstr("start must be a list of 3 numbers"));
}

TEST(MapYamlTest, RejectsUnknownKeys) {
  EXPECT_THAT(error_of("bounds: [0, 0, 1, 1]\nobstacle: []\n"),
              AllOf(HasSubstr("unknown key 'obstacle'"), HasSubstr("obstacles")));
  EXPECT_THAT(error_of("bounds: [0, 0, 1, 1]\nobstacles: [{x: 1, y: 1, r: 1, z: 0}]\n"),
              HasSubstr("unknown key 'z' in obstacles[0]"));
}

TEST(MapYamlTest, RejectsInvalidValuesWithTheMapChecks) {
  EXPECT_THAT(error_of("bounds: [0, 0, .nan, 1]\n"), HasSubstr("bounds must be finite"));
  EXPECT_THAT(error_of("bounds: [0, 0, .inf, 1]\n"), HasSubstr("bounds must be finite"));
  EXPECT_THAT(error_of("bounds: [5, 0, 1, 1]\n"), HasSubstr("empty or inverted"));
  EXPECT_THAT(error_of("bounds: [0, 0, 1, 1]\nobstacles: [{x: 1, y: 1, r: -1}]\n"),
              AllOf(HasSubstr("room.yaml"), HasSubstr("obstacle 0"), HasSubstr("radius -1")));
}

TEST(MapYamlTest, LoadsFilesAndNamesMissingOnes) {
  const std::string path = ::testing::TempDir() + "/conav_map_yaml_test.yaml";
  {
    std::ofstream out(path);
    out << "bounds: [0, 0, 2, 2]\nobstacles: [{x: 1, y: 1, r: 0.2}]\n";
  }
  EXPECT_EQ(load_map_file(path).map.obstacles.size(), 1u);
  std::remove(path.c_str());
  try {
    load_map_file(path);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr(path), HasSubstr("cannot be read")));
  }
}

TEST(MapYamlTest, AWorldMayHoldObstaclesThatShuttleAPlanningMapMayNot) {
  const std::string path = ::testing::TempDir() + "/conav_world_yaml_test.yaml";
  {
    std::ofstream out(path);
    out << "bounds: [0, 0, 10, 10]\n"
           "moving_obstacles: [{x: 5, y: 3, r: 0.3, vx: 0, vy: 0.5, span_m: 2}]\n";
  }
  const MapDocument world = load_world_file(path);
  ASSERT_EQ(world.moving_obstacles.size(), 1u);
  const sensing::ShuttlingCircle& c = world.moving_obstacles[0];
  EXPECT_DOUBLE_EQ(c.at(0.0).center.y(), 3.0);
  EXPECT_DOUBLE_EQ(c.at(2.0).center.y(), 4.0);  // 1 m out at 0.5 m/s...
  EXPECT_DOUBLE_EQ(c.at(4.0).center.y(), 5.0);  // ...the far end...
  EXPECT_DOUBLE_EQ(c.at(6.0).center.y(), 4.0);  // ...and back.
  EXPECT_DOUBLE_EQ(c.at(8.0).center.y(), 3.0);
  EXPECT_DOUBLE_EQ(c.at(6.0).center.x(), 5.0);
  EXPECT_DOUBLE_EQ(c.at(6.0).radius_m, 0.3);
  try {
    load_map_file(path);
    FAIL() << "a planning map took moving obstacles";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr(path), HasSubstr("conav-sim-robot --world")));
  }
  std::remove(path.c_str());
  EXPECT_THAT(error_of("bounds: [0, 0, 1, 1]\nmoving_obstacles: [{x: 1, y: 1, r: 0.2}]\n"),
              HasSubstr("moving_obstacles[0] needs"));
  EXPECT_THAT(error_of("bounds: [0, 0, 1, 1]\nmoving_obstacles: "
                       "[{x: 1, y: 1, r: 0.2, vx: .nan, vy: 0, span_m: 1}]\n"),
              HasSubstr("speed must be finite"));
  EXPECT_THAT(error_of("bounds: [0, 0, 1, 1]\nmoving_obstacles: "
                       "[{x: 1, y: 1, r: 0.2, vx: 0, vy: 0, span_m: -1}]\n"),
              HasSubstr("span_m must be finite and >= 0"));
  EXPECT_THAT(error_of("bounds: [0, 0, 1, 1]\nmoving_obstacles: "
                       "[{x: 1, y: 1, r: 0, vx: 0, vy: 0, span_m: 1}]\n"),
              HasSubstr("radius > 0"));
}

// Found by map_yaml_fuzz: a key or a name that is not a plain value escaped as yaml-cpp's
// own exception instead of a message.
TEST(MapYamlTest, RejectsKeysAndNamesThatAreNotPlainValues) {
  EXPECT_THAT(error_of("[a]: 1\nbounds: [0, 0, 1, 1]\n"), HasSubstr("must be a plain name"));
  EXPECT_THAT(error_of("name: {a: 1}\nbounds: [0, 0, 1, 1]\n"),
              HasSubstr("name must be a single value"));
}

}  // namespace
}  // namespace conav::config
