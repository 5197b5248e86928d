#include "server/report/plan_svg.h"

#include <gtest/gtest.h>

namespace conav::report {
namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
  return n;
}

TEST(PlanSvgTest, DrawsMapRingsTreePathStartAndGoal) {
  const geometry::Scenario s = geometry::builtin_scenario("default");
  planning::Tree t(s.goal);
  const auto a = t.add({8, 5, 0}, t.root(), 1.0, {{8, 5, 0}, {8.5, 5, 0}, {9, 5, 0}});
  t.add(s.start, a, 7.0, {s.start, {8, 5, 0}});
  const planning::PlannedTree tree(std::move(t), 2);
  const std::string svg = plan_svg(s, tree, 0.25);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  // Obstacles and their rings, plus the start dot.
  EXPECT_EQ(count(svg, "<circle"), 2 * s.map.obstacles.size() + 1);
  // The path; the tree's two edges are one <path>, the goal's cross another.
  EXPECT_EQ(count(svg, "<polyline"), 1u);
  EXPECT_EQ(count(svg, "stroke-dasharray"), 1u);
  EXPECT_EQ(count(svg, "<path"), 2u);
  EXPECT_EQ(count(svg, "id=\"tree\""), 1u);
  EXPECT_EQ(count(svg, " M"), 2u) << "the second edge starts a subpath, as the cross's stroke";
}

}  // namespace
}  // namespace conav::report
