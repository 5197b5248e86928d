#include "server/report/tree_json.h"

#include <gtest/gtest.h>

namespace conav::report {
namespace {

using planning::Tree;

struct Fixture {
  geometry::Scenario scenario = geometry::builtin_scenario("default");
  planning::PlannerParams params;
  planning::PlannedTree tree = make();

  planning::PlannedTree make() {
    Tree t(scenario.goal);
    const auto a = t.add({8, 5, 0}, t.root(), 1.0, {{8, 5, 0}, {8.5, 5, 0}, {9, 5, 0}});
    t.add(scenario.start, a, 7.0, {scenario.start, {8, 5, 0}});
    return planning::PlannedTree(std::move(t), 2);
  }
};

TEST(TreeJsonTest, HasTheDocumentedShape) {
  Fixture f;
  const nlohmann::json j = tree_json(f.scenario, f.params, f.tree);
  EXPECT_EQ(j["map"]["bounds"], nlohmann::json({0.0, 0.0, 10.0, 10.0}));
  ASSERT_EQ(j["map"]["obstacles"].size(), 9u);
  EXPECT_DOUBLE_EQ(j["map"]["obstacles"][0]["r"].get<double>(), 0.7);
  EXPECT_EQ(j["start"], nlohmann::json({1.0, 5.0, 0.0}));
  EXPECT_EQ(j["goal"], nlohmann::json({9.0, 5.0, 0.0}));
  for (const char* key : {"k_phi", "k_delta", "clearance_m", "edge_tolerance_m", "seed"}) {
    EXPECT_TRUE(j["params"].contains(key)) << key;
  }
  ASSERT_EQ(j["nodes"].size(), 3u);
  EXPECT_EQ(j["nodes"][0]["parent"], -1);
  EXPECT_TRUE(j["nodes"][0]["edge"].empty());
  EXPECT_EQ(j["nodes"][2]["parent"], 1);
  EXPECT_DOUBLE_EQ(j["nodes"][2]["cost"].get<double>(), 8.0);
  EXPECT_EQ(j["nodes"][1]["edge"].size(), 3u);
  EXPECT_EQ(j["nodes"][1]["edge"][2], nlohmann::json({9.0, 5.0, 0.0}));
  EXPECT_EQ(j["start_node"], 2);
  EXPECT_EQ(j["path"].size(), 4u);  // start, (8,5), (8.5,5), goal.
}

TEST(TreeJsonTest, ParamsListEveryPlannerParameter) {
  planning::PlannerParams p;
  p.max_nodes = 1234;
  p.steering.metric.k_delta = 2.5;
  const nlohmann::json j = planner_params_json(p);
  EXPECT_EQ(j["max_nodes"], 1234);
  EXPECT_DOUBLE_EQ(j["k_delta"].get<double>(), 2.5);
  EXPECT_EQ(j.size(), 19u);  // A new parameter must be added here and to the export.
}

}  // namespace
}  // namespace conav::report
