#include "server/report/scene_json.h"

#include <gtest/gtest.h>

#include "server/core/geometry/scenario.h"

namespace conav::report {
namespace {

using nlohmann::json;

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

const json* find_item(const json& drawing, const std::string& id) {
  for (const json& l : drawing["layers"]) {
    for (const json& i : l["items"]) {
      if (i.value("id", "") == id) return &i;
    }
  }
  return nullptr;
}

Scene a_scene() {
  const geometry::Scenario s = geometry::builtin_scenario("default");
  Scene scene{s.map,
              0.7,
              {{{1, 1, 0}, {2, 1, 0}}, {{2, 1, 0}, {3, 2, 0}}},
              {{1, 1, 0}, {5, 5, 0}},
              {},
              s.start.position(),
              s.goal.position()};
  return scene;
}

TEST(SceneJsonTest, TheDrawingHasTheDocumentedLayersIdsAndClasses) {
  const Scene scene = a_scene();
  const json d = scene_drawing(scene);
  std::vector<std::string> layers;
  for (const json& l : d["layers"]) layers.push_back(l["id"]);
  EXPECT_EQ(layers, (std::vector<std::string>{"map", "tree", "path", "trail", "marks"}));
  std::size_t obstacles = 0, rings = 0;
  for (const json& i : d["layers"][0]["items"]) {
    obstacles += i.value("class", "") == "obstacle";
    rings += i.value("class", "") == "obstacle-ring";
  }
  EXPECT_EQ(obstacles, scene.map.obstacles.size());
  EXPECT_EQ(rings, scene.map.obstacles.size());
  ASSERT_NE(find_item(d, "tree"), nullptr);
  EXPECT_EQ((*find_item(d, "tree"))["paths"].size(), 2u);
  ASSERT_NE(find_item(d, "path"), nullptr);
  EXPECT_EQ((*find_item(d, "path"))["points"].size(), 2u);
  EXPECT_EQ(find_item(d, "trail"), nullptr) << "no track: nothing drawn";
  ASSERT_NE(find_item(d, "goal"), nullptr);
  EXPECT_DOUBLE_EQ((*find_item(d, "goal"))["c"][0].get<double>(), scene.goal->x());
  EXPECT_DOUBLE_EQ(d["px_per_m"].get<double>(), 700.0 / 10.0);
}

TEST(SceneJsonTest, TheLiveLayerCarriesTheRobotsPoseAndScaledVectors) {
  LiveView v;
  v.robot = {2.0, 3.0, 0.5};
  v.force_n = {2.0, 0.0};
  v.u_cbf_mps = {0.0, 0.5};
  v.dynamic = {{{4, 4}, 0.3}};
  const json l = live_layer(v);
  EXPECT_EQ(l["id"], "live");
  const json d = {{"layers", json::array({l})}};
  const json* robot = find_item(d, "robot");
  ASSERT_NE(robot, nullptr);
  EXPECT_DOUBLE_EQ((*robot)["data"]["x"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ((*robot)["data"]["theta"].get<double>(), 0.5);
  const json* force = find_item(d, "vector-force");
  ASSERT_NE(force, nullptr);
  EXPECT_DOUBLE_EQ((*force)["b"][0].get<double>(), 2.0 + 2.0 * kForceDrawMPerN);
  const json* cbf = find_item(d, "vector-u-cbf");
  ASSERT_NE(cbf, nullptr);
  EXPECT_DOUBLE_EQ((*cbf)["b"][1].get<double>(), 3.0 + 0.5 * kVelocityDrawS);
  EXPECT_EQ(find_item(d, "temp-goal"), nullptr);
  EXPECT_EQ(l["items"][0]["class"], "dynamic-obstacle");
}

TEST(SceneJsonTest, TheSvgRendersEveryItemWithItsIdClassAndData) {
  json d = scene_drawing(a_scene());
  LiveView v;
  v.robot = {2.0, 3.0, 0.0};
  d["layers"].push_back(live_layer(v));
  const std::string svg = render_svg(d);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_EQ(count(svg, "class=\"obstacle\""), a_scene().map.obstacles.size());
  EXPECT_EQ(count(svg, "id=\"robot\""), 1u);
  EXPECT_EQ(count(svg, "data-x=\"2.0\""), 1u);
  EXPECT_EQ(count(svg, "class=\"vector\""), 4u);
  // The robot at (2, 3) on a 10 x 10 m map at 70 px/m with a 20 px margin.
  EXPECT_NE(svg.find("cx=\"160.0\" cy=\"510.0\" r=\"14.0\" id=\"robot\""), std::string::npos);
}

TEST(SceneJsonTest, AnUnknownShapeIsAnErrorNotASilentGap) {
  json d = scene_drawing(a_scene());
  d["layers"][0]["items"].push_back({{"shape", "hexagon"}});
  EXPECT_THROW(render_svg(d), std::invalid_argument);
}

}  // namespace
}  // namespace conav::report
