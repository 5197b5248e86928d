// Obstacles only the laser sees (the seed's Fig. 6c), with real processes: conav-sim-robot
// simulates a LIMO and its lidar in a world that holds an obstacle the planning map lacks,
// conav-robot reads /scan over Cyclone DDS and sends what it sees to the session, conav-station
// steers with the agreeable stylus pilot. With the laser the robot goes round and reaches the
// goal; with it off (the control) the same drive runs into the obstacle. The first drive
// with the laser is also watched by a Foxglove client and recorded as a ros2 bag: its scans
// are on both.
#include <time.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "server/core/sensing/shuttling_circle.h"
#include "tests/integration/process.h"
#include "tests/integration/recording_readers.h"

namespace conav::testing {
namespace {

using nlohmann::json;

const std::string kServer = CONAV_SERVER_PATH;
const std::string kCtl = CONAV_CTL_PATH;
const std::string kRobot = CONAV_ROBOT_PATH;
const std::string kStation = CONAV_STATION_PATH;
const std::string kSimRobot = CONAV_SIM_ROBOT_PATH;

constexpr double kRobotRadiusM = 0.2;
constexpr double kRingM = 0.768;  // sqrt(0.3^2 + d_safe 0.5): the CBF's ring of a 0.3 m circle.

// The planning map: a room the planner knows. Its straight-ish path from (1, 3) to (9, 3)
// passes (4.86, 3.19) about 5 s into the drive.
const char* const kRoom = R"(name: laser-room
bounds: [0, 0, 10, 6]
obstacles:
  - {x: 3.0, y: 1.5, r: 0.5}
  - {x: 6.5, y: 4.5, r: 0.5}
)";
const char* const kStart = "start: [1, 3, 0]\ngoal: [9, 3, 0]\n";

double monotonic_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = temp_path(name);
  std::ofstream(path) << text;
  return path;
}

struct LaserRun {
  bool at_goal = false;
  double min_clearance_m = 1e9;  ///< Robot body to the hidden obstacle's, from the snapshots.
  std::vector<double> centre_errors_m;   ///< Nearest sensed centre to the hidden one, per snapshot.
  std::vector<double> speed_errors_mps;  ///< Its velocity's error, per snapshot.
  int new_paths = 0;
  std::vector<std::string> robot_lines;
  json foxglove;  ///< What a Foxglove client saw (an observed drive's).
  json bag;       ///< The ros2 recording read with ROS 2's decoder (an observed drive's).
  json replayed;  ///< conav-ctl replay of it.
};

/// One drive in a world with `hidden` (at rest or shuttling), the laser on or off.
/// `stop_below_m`: a run without the laser ends once its clearance falls below this (what it
/// shows is shown; the rest of the drive is not needed). `observed`: the server records the
/// session in the ros2 profile and a Foxglove client watches it live (its scans included).
LaserRun drive(const sensing::ShuttlingCircle& hidden, bool laser, double stop_below_m = -1e9,
               bool observed = false) {
  LaserRun run;
  const std::string map = write_file("room.yaml", std::string(kRoom) + kStart);
  const std::string recordings = temp_path("laser_recordings");
  std::filesystem::create_directories(recordings);
  const std::string config =
      write_file("laser_server.yaml", "recording:\n  dir: " + recordings + "\n  profile: ros2\n");
  char hidden_yaml[256];
  std::snprintf(hidden_yaml, sizeof(hidden_yaml),
                "moving_obstacles:\n  - {x: %.3f, y: %.3f, r: %.3f, vx: %.3f, vy: %.3f, "
                "span_m: %.3f}\n",
                hidden.start.center.x(), hidden.start.center.y(), hidden.start.radius_m,
                hidden.velocity_mps.x(), hidden.velocity_mps.y(), hidden.span_m);
  const std::string world =
      write_file("world.yaml", std::string(kRoom) + hidden_yaml + "start: [1, 3, 0]\n");

  std::vector<std::string> server_args{kServer, "--listen", "127.0.0.1:0", "--metrics-listen",
                                       "off",   "--store",  test_store()};
  if (observed) {
    server_args.insert(server_args.end(), {"--config", config, "--foxglove-listen", "127.0.0.1:0"});
  }
  ChildProcess server(server_args);
  const std::string address = start_server(server);
  std::unique_ptr<ChildProcess> foxglove;
  if (observed) {
    const std::string said = server.read_line();
    const std::string prefix = "conav-server: Foxglove WebSocket on ";
    EXPECT_EQ(said.rfind(prefix, 0), 0u) << said;
    foxglove = std::make_unique<ChildProcess>(
        std::vector<std::string>{node_path(), kBrowserDir + "/foxglove_client.mjs",
                                 said.substr(prefix.size()), "foxglove.websocket.v1", "120"});
    EXPECT_EQ(foxglove->read_line(30'000), "ready");
  }
  const ProcessResult made = run_process(
      kCtl + " --server " + address + " --json create-session --turn-toward-safe-velocity --map " +
      map + (observed ? " --record" : ""));
  EXPECT_EQ(made.exit_code, 0) << made.err;
  const json j = json::parse(made.out);
  const std::string id = j["session_id"], token = j["token"], watch_token = j["watch_token"];
  ChildProcess watch({kCtl, "--server", address, "--json", "watch", id, "--token", watch_token});
  ChildProcess sim_robot({kSimRobot, "--world", world});
  std::vector<std::string> robot_args{kRobot,    "--server", address,  "--session", id,
                                      "--token", token,      "--base", "dds"};
  if (!laser) robot_args.insert(robot_args.end(), {"--scan-topic", ""});
  ChildProcess robot(robot_args);
  ChildProcess station(
      {kStation, "--server", address, "--session", id, "--token", token, "--exit-at-goal"});

  std::optional<double> world_start;
  const double started = monotonic_s();
  while (!run.at_goal && run.min_clearance_m >= stop_below_m && monotonic_s() - started < 45.0) {
    const std::string line = watch.read_line(2000);
    if (line.empty()) break;
    const double now = monotonic_s();
    if (!world_start) {
      // The world's clock starts with the base's first motion; the simulator says when.
      const std::string said = sim_robot.read_line(5);
      double t = 0.0;
      if (std::sscanf(said.c_str(), "conav-sim-robot: world clock started at t=%lf", &t) == 1) {
        world_start = t;
      }
    }
    const json snap = json::parse(line);
    for (const auto& e : snap["events"]) {
      run.new_paths += e.get<std::string>().rfind("new path", 0) == 0 ? 1 : 0;
    }
    run.at_goal = snap["info"]["state"] == "SESSION_STATE_AT_GOAL";
    // Where the obstacle is now (a snapshot is at most a few ms old when it arrives).
    const geometry::Circle o = hidden.at(world_start ? now - *world_start : 0.0);
    const json& pose = snap["info"]["robot_pose"];
    const double d = std::hypot(pose["x_m"].get<double>() - o.center.x(),
                                pose["y_m"].get<double>() - o.center.y());
    run.min_clearance_m = std::min(run.min_clearance_m, d - o.radius_m - kRobotRadiusM);
    std::optional<std::pair<double, double>> nearest;  // Centre error, speed error.
    for (const auto& s : snap["sensed_obstacles"]) {
      const double e = std::hypot(s["circle"]["x_m"].get<double>() - o.center.x(),
                                  s["circle"]["y_m"].get<double>() - o.center.y());
      const double ev = std::hypot(s["velocity_mps"]["x"].get<double>() - hidden.velocity_mps.x(),
                                   s["velocity_mps"]["y"].get<double>() - hidden.velocity_mps.y());
      if (!nearest || e < nearest->first) nearest = {e, ev};
    }
    if (nearest && nearest->first < 0.5) {
      run.centre_errors_m.push_back(nearest->first);
      run.speed_errors_mps.push_back(nearest->second);
    }
  }
  station.signal(SIGTERM);
  station.wait(5000);
  robot.signal(SIGTERM);
  for (std::string l; !(l = robot.read_line(3000)).empty();) run.robot_lines.push_back(l);
  EXPECT_EQ(robot.wait(5000), 0);
  sim_robot.signal(SIGTERM);
  EXPECT_EQ(sim_robot.wait(5000), 0);
  watch.signal(SIGTERM);
  watch.wait(2000);
  if (observed) {
    // Closed: the Foxglove client sees it go and says what it saw; the recording ends.
    EXPECT_EQ(
        run_process(kCtl + " --server " + address + " close " + id + " --token " + token).exit_code,
        0);
    run.foxglove = json::parse(foxglove->read_line(30'000));
    const std::string file = recordings + "/" + id + ".mcap";
    run.replayed = replay_when_complete(kCtl, file);
    run.bag = node("read_ros2_bag.mjs", file);
  }
  server.signal(SIGTERM);
  EXPECT_EQ(server.wait(5000), 0);
  EXPECT_TRUE(world_start.has_value()) << "conav-sim-robot said when its world started";
  std::fprintf(stderr,
               "laser %s: at goal %d, min clearance to the hidden obstacle %.3f m, %zu "
               "snapshots saw it, %d new paths\n",
               laser ? "on" : "off", run.at_goal, run.min_clearance_m, run.centre_errors_m.size(),
               run.new_paths);
  return run;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 1e9 : v[v.size() / 2];
}

class LaserTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ::setenv("CYCLONEDDS_URI", "file://" CONAV_SOURCE_DIR "/deploy/cyclonedds.xml", 1);
  }
};

TEST_F(LaserTest, TheRobotGoesRoundAnObstacleOnlyTheLaserSees) {
  sensing::ShuttlingCircle hidden;  // On the suggested path, at rest.
  hidden.start = {Eigen::Vector2d(4.86, 3.19), 0.3};

  const LaserRun off = drive(hidden, false, 0.0);
  EXPECT_LT(off.min_clearance_m, 0.0) << "without the laser the drive runs into it";
  EXPECT_TRUE(off.centre_errors_m.empty()) << "and nothing was sensed";

  const LaserRun on = drive(hidden, true, -1e9, true);
  EXPECT_TRUE(on.at_goal);
  EXPECT_GT(on.min_clearance_m, 0.0) << "no collision";
  // Watched live in Foxglove and recorded as a ros2 bag, the scans came with it: the laser's
  // returns as it saw them, placed in the map where the robot had it.
  const std::string scan_topic =
      "/conav/" + on.foxglove["sessions_seen"][0].get<std::string>() + "/scan";
  EXPECT_TRUE(on.foxglove["decode_errors"].empty()) << on.foxglove["decode_errors"].dump();
  EXPECT_EQ(on.foxglove["channels"][scan_topic]["schemaName"], "foxglove.LaserScan");
  const json& live = on.foxglove["scan"];
  ASSERT_TRUE(live.is_object()) << on.foxglove.dump();
  EXPECT_GE(live["n"].get<int>(), 20) << "scan after scan";
  EXPECT_EQ(live["frame"], "map");
  EXPECT_GT(live["beams"].get<int>(), 100);
  EXPECT_GT(live["hits"].get<int>(), 0) << "walls and the hidden obstacle return";
  EXPECT_EQ(on.bag["roundtrip_mismatches"], 0) << on.bag["first_mismatch"].dump();
  EXPECT_EQ(on.bag["counts"].value("/scan", 0), on.replayed["messages"].value("/scan", -1));
  EXPECT_GE(on.bag["counts"].value("/scan", 0), 20);
  EXPECT_EQ(on.bag["tf_children"], json::array({"map->base_link", "map->laser"}));
  const json& recorded = on.bag["scan"];
  ASSERT_TRUE(recorded.is_object()) << on.bag.dump();
  EXPECT_EQ(recorded["frame"], "laser");
  EXPECT_EQ(recorded["beams"], live["beams"]);
  EXPECT_TRUE(recorded["stamp_matches_log_time"].get<bool>());
  std::fprintf(stderr,
               "scans: %d live in Foxglove (%d beams, %d returns in the last), %d in the bag\n",
               live["n"].get<int>(), live["beams"].get<int>(), live["hits"].get<int>(),
               on.bag["counts"].value("/scan", 0));
  ASSERT_GE(on.centre_errors_m.size(), 20u) << "the sensed set showed it, scan after scan";
  const double err = median(on.centre_errors_m);
  std::fprintf(stderr, "sensed centre error: median %.3f m, largest %.3f m\n", err,
               *std::max_element(on.centre_errors_m.begin(), on.centre_errors_m.end()));
  EXPECT_LT(err, 0.1);
  EXPECT_GE(on.new_paths, 1) << "the server offered a path round it";
  bool reported = false;
  for (const auto& l : on.robot_lines) {
    reported = reported || l.find("scans sent as sensed obstacles") != std::string::npos;
  }
  EXPECT_TRUE(reported) << "conav-robot accounts for its scans";
}

TEST_F(LaserTest, TheRobotWaitsForAMovingObstacleCrossingItsPath) {
  // Shuttles across the path at 0.3 m/s, timed to be on it (4.86, 3.19) when the robot gets
  // there about 5.2 s into the drive.
  sensing::ShuttlingCircle crossing;
  crossing.start = {Eigen::Vector2d(4.86, 3.19 - 0.3 * 5.2), 0.3};
  crossing.velocity_mps = Eigen::Vector2d(0.0, 0.3);
  crossing.span_m = 3.0;

  const LaserRun off = drive(crossing, false, kRingM - 0.3 - kRobotRadiusM);
  EXPECT_LT(off.min_clearance_m, kRingM - 0.3 - kRobotRadiusM)
      << "without the laser the robot comes inside its safety ring";

  const LaserRun on = drive(crossing, true);
  EXPECT_TRUE(on.at_goal);
  EXPECT_GT(on.min_clearance_m, 0.0) << "no collision";
  ASSERT_GE(on.centre_errors_m.size(), 20u);
  EXPECT_LT(median(on.centre_errors_m), 0.1);
  const double v_err = median(on.speed_errors_mps);
  std::fprintf(stderr, "sensed velocity error: median %.3f m/s\n", v_err);
  EXPECT_LT(v_err, 0.1) << "the tracker estimated its velocity";
}

}  // namespace
}  // namespace conav::testing
