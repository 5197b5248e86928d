// Runs the real conav-sim binary and checks what it writes.
#include <cmath>
#include <cstdio>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/integration/process.h"
#include "tests/support/tree_invariants.h"

namespace conav::testing {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::Not;

const std::string kSim = CONAV_SIM_PATH;

geometry::Pose2 pose_of(const json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}

/// Rebuilds what the checker needs from an --export-tree document alone.
struct Export {
  geometry::Scenario scenario;
  planning::PlannerParams params;
  std::vector<NodeView> nodes;
  std::vector<geometry::Pose2> path;
  long start_node = -1;
};

Export parse_export(const json& j) {
  Export e;
  const json& b = j.at("map").at("bounds");
  e.scenario.map.bounds = {b[0], b[1], b[2], b[3]};
  for (const json& o : j.at("map").at("obstacles")) {
    e.scenario.map.obstacles.push_back({Eigen::Vector2d(o.at("x"), o.at("y")), o.at("r")});
  }
  e.scenario.start = pose_of(j.at("start"));
  e.scenario.goal = pose_of(j.at("goal"));
  const json& p = j.at("params");
  e.params.steering.metric.k_phi = p.at("k_phi");
  e.params.steering.metric.k_delta = p.at("k_delta");
  e.params.steering.step_m = p.at("edge_step_m");
  e.params.steering.tolerance_m = p.at("edge_tolerance_m");
  e.params.clearance_m = p.at("clearance_m");
  for (const json& n : j.at("nodes")) {
    NodeView v{pose_of(n.at("pose")), n.at("parent").get<long>(), n.at("cost").get<double>(), {}};
    for (const json& q : n.at("edge")) v.edge.push_back(pose_of(q));
    e.nodes.push_back(std::move(v));
  }
  for (const json& q : j.at("path")) e.path.push_back(pose_of(q));
  e.start_node = j.at("start_node").get<long>();
  return e;
}

TEST(ConavSimPlanTest, ExportedTreesKeepEveryInvariantForAnySeed) {
  for (const char* scenario : {"default", "trap"}) {
    for (int seed : {1, 17, 123, 9001}) {
      const std::string file = temp_path("tree.json");
      const ProcessResult r =
          run_process(kSim + " plan --scenario " + scenario + " --seed " + std::to_string(seed) +
                      " --nodes 700 --json --export-tree " + file);
      ASSERT_EQ(r.exit_code, 0) << r.err;
      const json summary = json::parse(r.out);
      EXPECT_EQ(summary["nodes"], 700);
      const Export e = parse_export(json::parse(read_text(file)));
      std::remove(file.c_str());
      EXPECT_EQ(e.nodes.size(), 700u);
      EXPECT_EQ(e.params.clearance_m, 0.25);
      ASSERT_GE(e.start_node, 0);
      const auto bad = tree_violations(e.nodes, e.scenario, e.params, e.start_node, e.path);
      EXPECT_TRUE(bad.empty()) << scenario << " seed " << seed << ": "
                               << ::testing::PrintToString(bad);
      // The exported path really is the start node's branch, edge after edge.
      std::vector<geometry::Pose2> branch;
      for (long id = e.start_node; e.nodes[id].parent >= 0; id = e.nodes[id].parent) {
        const auto& edge = e.nodes[id].edge;
        branch.insert(branch.end(), edge.begin() + (branch.empty() ? 0 : 1), edge.end());
      }
      EXPECT_EQ(branch, e.path);
    }
  }
}

TEST(ConavSimPlanTest, JsonSummaryHasTheDocumentedKeys) {
  const ProcessResult r = run_process(kSim + " plan --nodes 300 --seed 4 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  for (const char* key : {"nodes", "plan_time_s", "path_cost", "path_length_m", "params"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_GT(j["path_cost"].get<double>(), j["path_length_m"].get<double>() * 0.99);
  EXPECT_EQ(j["params"]["seed"], 4);
  EXPECT_EQ(j["params"]["max_nodes"], 300);
}

TEST(ConavSimPlanTest, WritesAPictureAndAReadableSummary) {
  const std::string svg = temp_path("plan.svg");
  const ProcessResult r = run_process(kSim + " plan --nodes 300 --svg " + svg);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, AllOf(HasSubstr("solved"), HasSubstr("nodes        300"),
                           HasSubstr("path length"), HasSubstr(svg)));
  const std::string text = read_text(svg);
  std::remove(svg.c_str());
  EXPECT_EQ(text.rfind("<svg", 0), 0u);
  EXPECT_GT(text.size(), 10000u);
}

TEST(ConavSimPlanTest, MapFilesPlanLikeBuiltins) {
  const std::string map = temp_path("map.yaml");
  {
    std::ofstream out(map);
    out << "name: corridor\nbounds: [0, 0, 6, 3]\nobstacles:\n  - {x: 3, y: 1.5, r: 0.5}\n"
           "start: [0.5, 1.5, 0]\ngoal: [5.5, 1.5, 0]\n";
  }
  const ProcessResult r = run_process(kSim + " plan --map " + map + " --nodes 300 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["scenario"], "corridor");
  // --start overrides the file's.
  const ProcessResult moved =
      run_process(kSim + " plan --map " + map + " --nodes 300 --json --start 0.5,0.6,0");
  ASSERT_EQ(moved.exit_code, 0) << moved.err;
  std::remove(map.c_str());
}

/// The office's image (deploy/maps/office.pgm, P5 with one comment line), read here on its
/// own: which cells are anything but free (shade 254), row 0 the image's top.
struct OfficeImage {
  int width = 0, height = 0;
  std::vector<unsigned char> px;
  bool blocked(int x, int y) const {  // x, y in cells from the bottom-left corner.
    if (x < 0 || y < 0 || x >= width || y >= height) return true;
    return px[static_cast<std::size_t>(height - 1 - y) * width + x] != 254;
  }
};

OfficeImage read_office() {
  std::ifstream in(CONAV_SOURCE_DIR "/deploy/maps/office.pgm", std::ios::binary);
  std::string magic, comment;
  OfficeImage img;
  int maxval = 0;
  std::getline(in, magic);
  std::getline(in, comment);
  in >> img.width >> img.height >> maxval;
  in.get();
  img.px.resize(static_cast<std::size_t>(img.width) * img.height);
  in.read(reinterpret_cast<char*>(img.px.data()), static_cast<std::streamsize>(img.px.size()));
  EXPECT_EQ(magic, "P5");
  EXPECT_TRUE(in.good());
  return img;
}

// The office floor (a SLAM-style map_server map): planned on through the doors, every edge
// point at least the clearance from any cell that is not free (judged from the image itself,
// origin -0.5, -0.5 at 0.05 m), and the grid drawn under the tree. Breaking it looks like: an
// edge through a wall or a door jamb, or a picture without the grid.
TEST(ConavSimPlanTest, TheOfficeGridMapPlansClearOfItsWallsAndDrawsTheGrid) {
  const std::string svg = temp_path("office.svg"), tree = temp_path("office.json");
  const ProcessResult r =
      run_process(kSim + " plan --map " CONAV_SOURCE_DIR "/deploy/maps/office.yaml --nodes 3000 " +
                  "--json --svg " + svg + " --export-tree " + tree);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["status"], "solved");
  const std::string picture = read_text(svg);
  const std::size_t image = picture.find("<image ");
  ASSERT_NE(image, std::string::npos) << "no grid image";
  EXPECT_NE(picture.find("id=\"grid\"", image), std::string::npos);
  const OfficeImage img = read_office();
  ASSERT_EQ(img.width, 660);
  const json t = json::parse(read_text(tree));
  const double clearance = t.at("params").at("clearance_m");
  const int reach = static_cast<int>(std::ceil(clearance / 0.05)) + 1;
  std::size_t points = 0;
  for (const json& n : t.at("nodes")) {
    for (const json& q : n.at("edge")) {
      const double gx = (q.at(0).get<double>() + 0.5) / 0.05,
                   gy = (q.at(1).get<double>() + 0.5) / 0.05;
      for (int y = static_cast<int>(gy) - reach; y <= static_cast<int>(gy) + reach; ++y) {
        for (int x = static_cast<int>(gx) - reach; x <= static_cast<int>(gx) + reach; ++x) {
          if (!img.blocked(x, y)) continue;
          // The distance from the point to the cell's square.
          const double dx = std::max({x - gx, 0.0, gx - x - 1.0}),
                       dy = std::max({y - gy, 0.0, gy - y - 1.0});
          ASSERT_GE(std::hypot(dx, dy) * 0.05, clearance) << "edge point " << q.dump();
        }
      }
      ++points;
    }
  }
  EXPECT_GT(points, 10000U);
  std::remove(svg.c_str());
  std::remove(tree.c_str());
}

// Bad input: one line on stderr naming the problem, exit code 2, nothing on stdout, no crash.
void expect_clean_failure(const std::string& args, const std::string& expected) {
  const ProcessResult r = run_process(kSim + " " + args);
  EXPECT_EQ(r.exit_code, 2) << args;
  EXPECT_THAT(r.err, HasSubstr(expected)) << args;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
  EXPECT_THAT(r.err, Not(HasSubstr("terminate"))) << args;
  EXPECT_TRUE(r.out.empty()) << args;
}

TEST(ConavSimPlanTest, BadInputGetsOneLineAndExitTwo) {
  const std::string broken = temp_path("broken.yaml");
  const std::string not_map = temp_path("not_map.yaml");
  const std::string no_goal = temp_path("no_goal.yaml");
  std::ofstream(broken) << "bounds: [0, 0, 1\n";
  std::ofstream(not_map) << "hello: world\n";
  std::ofstream(no_goal) << "bounds: [0, 0, 5, 5]\nstart: [1, 1, 0]\n";
  expect_clean_failure("plan --map " + broken, "not valid YAML");
  expect_clean_failure("plan --map " + not_map, "not a conav map");
  expect_clean_failure("plan --map " + no_goal, "has no goal");
  expect_clean_failure("plan --map /nonexistent/map.yaml", "--map");
  expect_clean_failure("plan --scenario nowhere", "unknown scenario 'nowhere'");
  expect_clean_failure("plan --start 3,5.2,0", "start pose (3, 5.2, 0)");
  expect_clean_failure("plan --goal 1,nan,0", "is not a pose");
  expect_clean_failure("plan --nodes 1", "--nodes");
  expect_clean_failure("plan --clearance-m -1", "--clearance-m");
  expect_clean_failure("plan --bogus", "bogus");
  expect_clean_failure("", "subcommand");
  expect_clean_failure("plan --svg /nonexistent/dir/plan.svg --nodes 50", "cannot write");
  for (const auto& f : {broken, not_map, no_goal}) std::remove(f.c_str());
}

TEST(ConavSimPlanTest, UnsolvableStartExitsOneWithAnExplanation) {
  const std::string map = temp_path("walled.yaml");
  // A wall of overlapping circles from floor to ceiling.
  std::ofstream out(map);
  out << "bounds: [0, 0, 6, 3]\nobstacles:\n";
  for (double y = 0.0; y <= 3.0; y += 0.4) out << "  - {x: 3, y: " << y << ", r: 0.3}\n";
  out << "start: [0.5, 1.5, 0]\ngoal: [5.5, 1.5, 0]\n";
  out.close();
  const ProcessResult r = run_process(kSim + " plan --map " + map + " --time-limit-s 0.3");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.out, HasSubstr("timeout: the start was not connected"));
  std::remove(map.c_str());
}

}  // namespace
}  // namespace conav::testing
