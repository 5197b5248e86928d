// The operator page in a real browser and the recording read by an independent reader:
// conav-server with its page and recordings on, a recorded session driven by conav-robot and
// conav-station (simulated devices; the simulated pilot disagrees for a while), Debian's
// headless Chromium on the page (tests/browser/operator_page.mjs), npm's @mcap/core on the
// file (tests/browser/read_mcap.mjs), and conav-ctl replay on it too; then the file converted
// to the ros2 profile (conav-ctl convert) and read as ROS 2's tools read it
// (tests/browser/read_ros2_bag.mjs).
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/integration/process.h"
#include "tests/integration/recording_readers.h"

namespace conav::testing {
namespace {

using nlohmann::json;

const std::string kServer = CONAV_SERVER_PATH;
const std::string kCtl = CONAV_CTL_PATH;
const std::string kRobot = CONAV_ROBOT_PATH;
const std::string kStation = CONAV_STATION_PATH;
TEST(OperatorPageTest, TheLivePageFollowsADisagreementRunAndItsRecordingReadsBackInAnotherReader) {
  ASSERT_TRUE(std::filesystem::exists(kBrowserDir + "/node_modules/puppeteer-core"))
      << "npm packages missing: run deploy/install-deps.sh";
  const std::string dir = temp_path("operator_page");
  const std::string recordings = dir + "/recordings";
  std::filesystem::create_directories(recordings);
  const std::string config = dir + "/server.yaml";
  std::ofstream(config) << "http_listen: 127.0.0.1:0\nrecording:\n  dir: " << recordings << "\n";
  ChildProcess server({kServer, "--config", config, "--listen", "127.0.0.1:0", "--metrics-listen",
                       "off", "--store", test_store()});
  const std::string address = start_server(server);
  const std::string page_line = server.read_line();
  const std::string prefix = "conav-server: operator page on ";
  ASSERT_EQ(page_line.rfind(prefix, 0), 0u) << page_line;
  const std::string url = page_line.substr(prefix.size());

  const ProcessResult made =
      run_process(kCtl + " --server " + address +
                  " --json create-session --record --turn-toward-safe-velocity --d-max 0.3");
  ASSERT_EQ(made.exit_code, 0) << made.err;
  const json created = json::parse(made.out);
  const std::string id = created["session_id"], token = created["token"],
                    watch = created["watch_token"];
  const double goal_x = created["info"]["goal"]["x_m"], goal_y = created["info"]["goal"]["y_m"];
  const char* keep = std::getenv("CONAV_SCREENSHOT");  // Where the README's picture is made.
  const std::string shot = keep ? keep : dir + "/operator-page.png";
  ChildProcess browser(
      {node_path(), kBrowserDir + "/operator_page.mjs", url, id, watch, shot, "90"});
  ASSERT_EQ(browser.read_line(60'000), "live") << "the page is up before the drive starts";
  ChildProcess robot({kRobot, "--server", address, "--session", id, "--token", token});
  // The pilot steers left for 2 s, 4 s in: more than d_max (0.3 m) off the path, so
  // Algorithm 3 offers another.
  ChildProcess station({kStation, "--server", address, "--session", id, "--token", token,
                        "--exit-at-goal", "--sim-disagree-at-s", "4", "--sim-disagree-for-s", "2"});
  const std::string findings = browser.read_line(150'000);
  EXPECT_EQ(browser.wait(20'000), 0);
  ASSERT_FALSE(findings.empty()) << "the browser script said nothing";
  const json seen = json::parse(findings);
  ASSERT_TRUE(seen.contains("last")) << seen.dump();
  EXPECT_TRUE(seen["console_errors"].empty()) << seen["console_errors"].dump();

  // Listed, with its state and who is connected.
  EXPECT_EQ(seen["listed"]["cells"][0], id);
  // Drawn: the map with its rings, the tree, the path, the four vectors, the trail.
  const json& last = seen["last"];
  EXPECT_GT(last["obstacles"].get<int>(), 0);
  EXPECT_EQ(last["rings"], last["obstacles"]);
  EXPECT_TRUE(last["tree"].get<bool>());
  EXPECT_TRUE(last["path"].get<bool>());
  EXPECT_EQ(last["vectors"], 4);
  EXPECT_GT(last["trail_points"].get<int>(), 50);
  EXPECT_GT(last["plot_samples"].get<int>(), 100);
  // The drawn robot moves, and ends at the goal.
  const json& positions = seen["positions"];
  ASSERT_GT(positions.size(), 8u);
  std::set<std::pair<long, long>> distinct;
  for (const json& p : positions) {
    distinct.insert({std::lround(p[0].get<double>() * 10), std::lround(p[1].get<double>() * 10)});
  }
  EXPECT_GT(distinct.size(), positions.size() / 3) << "the drawn position changes over time";
  EXPECT_EQ(last["state"], "at_goal");
  EXPECT_LT(std::hypot(last["x"].get<double>() - goal_x, last["y"].get<double>() - goal_y), 0.5);
  // The event log: ready, a new path from the disagreement, the goal.
  std::set<std::string> kinds;
  for (const json& k : last["events"]) kinds.insert(k.get<std::string>());
  EXPECT_TRUE(kinds.contains("ready")) << last["events"].dump();
  EXPECT_TRUE(kinds.contains("new-path")) << last["events"].dump();
  EXPECT_TRUE(kinds.contains("at-goal")) << last["events"].dump();
  const double rate = seen["updates_per_s"].get<double>();
  EXPECT_GE(rate, 20.0) << "live updates per second in the browser";
  RecordProperty("updates_per_s", std::to_string(rate));
  std::printf("operator page: %.1f updates/s over %.1f s in the browser; screenshot %s\n", rate,
              seen["seconds"].get<double>(), shot.c_str());
  // A wrong token: the page says why, and draws nothing of the session.
  EXPECT_NE(seen["bad_token"]["error"].get<std::string>().find("refused"), std::string::npos)
      << seen["bad_token"].dump();
  EXPECT_FALSE(seen["bad_token"]["robot_drawn"].get<bool>());
  EXPECT_EQ(seen["bad_token"]["obstacles_drawn"], 0);
  EXPECT_TRUE(std::filesystem::exists(shot));
  EXPECT_EQ(station.wait(30'000), 0);

  // Closed, its recording is finished (summary and footer) within the recorder's tick.
  ASSERT_EQ(
      run_process(kCtl + " --server " + address + " close " + id + " --token " + token).exit_code,
      0);
  const std::string file = recordings + "/" + id + ".mcap";
  const json replayed = replay_when_complete(kCtl, file);
  ASSERT_TRUE(replayed.value("complete", false)) << replayed.dump();

  // The independent reader: every message back through the indexes, each decoded with the
  // schema embedded in the file.
  const json read = node("read_mcap.mjs", file);
  ASSERT_TRUE(read.contains("counts")) << read.dump();
  EXPECT_EQ(read["messages"], read["statistics_messages"]);
  EXPECT_GT(read["chunks"].get<int>(), 1);
  // No time-order check here: an indexed reader sorts by log time, so it could never fail.
  EXPECT_TRUE(read["pilot_seq_increasing"].get<bool>());
  for (const char* topic :
       {"/pilot/command", "/pilot/guidance", "/robot/state", "/robot/drive", "/session/snapshot",
        "/session/obstacles", "/session/tree", "/session/path", "/session/map"}) {
    EXPECT_GT(read["counts"].value(topic, 0), 0) << topic;
    EXPECT_EQ(read["counts"].value(topic, 0), replayed["messages"].value(topic, -1))
        << topic << ": the same count in conav-ctl replay's own reader";
  }
  const std::set<std::string> schemas(read["schemas"].begin(), read["schemas"].end());
  EXPECT_TRUE(schemas.contains("conav.v1.GuidanceReply"));
  EXPECT_TRUE(schemas.contains("conav.v1.SessionSnapshot"));
  EXPECT_GT(read["robot_x_max"].get<double>(), goal_x - 0.5) << "decoded poses reach the goal";
  EXPECT_GT(read["replies_at_goal"].get<int>(), 0);
  EXPECT_GT(read["tree_nodes"].get<int>(), 100);
  EXPECT_GE(read["new_path_replies"].get<int>(), 1);

  // conav-ctl replay's summary and its figures.
  ASSERT_FALSE(replayed["time_to_goal_s"].is_null());
  EXPECT_GT(replayed["time_to_goal_s"].get<double>(), 5.0);
  EXPECT_GT(replayed["min_clearance_m"].get<double>(), 0.2) << "the robot (0.2 m) never touched";
  EXPECT_GE(replayed["new_paths"].get<int>(), 1);
  EXPECT_GT(replayed["force_n"]["max"].get<double>(), 0.0);
  EXPECT_GT(replayed["round_trip_ms"]["n"].get<int>(), 100);
  const std::string svg = dir + "/replay.svg", plots = dir + "/plots.svg";
  ASSERT_EQ(
      run_process(kCtl + " replay " + file + " --svg " + svg + " --plots-svg " + plots).exit_code,
      0);
  EXPECT_NE(read_text(svg).find("id=\"tree\""), std::string::npos);
  EXPECT_NE(read_text(svg).find("id=\"trail\""), std::string::npos);
  EXPECT_NE(read_text(plots).find("|F| (N)"), std::string::npos);

  // Converted to the ros2 profile: every message that has a ROS counterpart, each decoded
  // and written again byte for byte by ROS 2's own (npm) serializer.
  const std::string ros2 = dir + "/ros2.mcap";
  const ProcessResult converted = run_process(kCtl + " convert " + file + " " + ros2 +
                                              " --profile ros2 --cmd-vel-type twist-stamped");
  ASSERT_EQ(converted.exit_code, 0) << converted.err;
  const json bag = node("read_ros2_bag.mjs", ros2);
  ASSERT_TRUE(bag.contains("counts")) << bag.dump();
  EXPECT_EQ(bag["profile"], "ros2");
  EXPECT_EQ(bag["roundtrip_mismatches"], 0) << bag["first_mismatch"].dump();
  const json& counts = read["counts"];
  EXPECT_EQ(bag["counts"]["/odom"], counts["/robot/state"]);
  EXPECT_EQ(bag["counts"]["/tf"], counts["/robot/state"]);
  EXPECT_EQ(bag["counts"]["/cmd_vel"], counts["/robot/drive"]);
  EXPECT_EQ(bag["counts"]["/conav/pilot"], counts["/pilot/command"]);
  EXPECT_EQ(bag["counts"]["/conav/force"], counts["/pilot/guidance"]);
  EXPECT_EQ(bag["counts"]["/conav/path"], counts["/session/path"]);
  EXPECT_EQ(bag["counts"]["/conav/tree"], counts["/session/tree"]);
  EXPECT_EQ(bag["counts"]["/conav/obstacles"].get<int>(),
            counts["/session/obstacles"].get<int>() + counts["/session/map"].get<int>());
  for (const json& c : bag["channels"]) {
    if (c["topic"] == "/cmd_vel") {
      EXPECT_EQ(c["schema"], "geometry_msgs/msg/TwistStamped");
    }
  }
  EXPECT_GT(bag["odom_last"]["x"].get<double>(), goal_x - 0.5) << "decoded /odom reaches the goal";
  EXPECT_GT(bag["tree_points"].get<int>(), 200);
  const json back = json::parse(run_process(kCtl + " --json replay " + ros2).out);
  EXPECT_EQ(back["profile"], "ros2");
  EXPECT_EQ(back["messages"], bag["counts"]) << "conav-ctl replay reads the ros2 file too";
  EXPECT_NEAR(back["min_clearance_m"].get<double>(), replayed["min_clearance_m"].get<double>(),
              1e-6);
  server.signal(SIGTERM);
  EXPECT_EQ(server.wait(10'000), 0);
}

}  // namespace
}  // namespace conav::testing
