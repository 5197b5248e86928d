// Recordings in the ROS 2 profile, read as ROS 2's tools read them: conav-server with
// `recording.profile: ros2`, a session on a grid map (map_server YAML + PGM) driven to its
// goal by conav-robot and conav-station, its file read by npm's @mcap/core and decoded with
// @foxglove/rosmsg2-serialization from the file's own ros2msg schemas
// (tests/browser/read_ros2_bag.mjs), by conav-ctl replay, and converted back to conav's
// profile by conav-ctl convert.
#include <cmath>
#include <filesystem>
#include <fstream>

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

/// A 10 m x 6 m room at 5 cm a cell: walls 20 cm thick and a 1 m x 1.5 m block off the
/// straight line from start to goal. Returns how many cells are occupied.
int write_room(const std::string& dir) {
  constexpr int kW = 200, kH = 120;
  std::string cells;
  int occupied = 0;
  for (int row = 0; row < kH; ++row) {
    const int y = kH - 1 - row;  // The image's first row is the map's top.
    for (int x = 0; x < kW; ++x) {
      const bool wall = x < 4 || x >= kW - 4 || y < 4 || y >= kH - 4;
      const bool block = x >= 90 && x < 110 && y >= 70 && y < 100;
      cells.push_back(static_cast<char>(wall || block ? 0 : 254));
      occupied += wall || block;
    }
  }
  std::ofstream(dir + "/room.pgm", std::ios::binary) << "P5\n"
                                                     << kW << " " << kH << "\n255\n"
                                                     << cells;
  std::ofstream(dir + "/room.yaml") << "image: room.pgm\nmode: trinary\nresolution: 0.05\n"
                                       "origin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                                       "occupied_thresh: 0.65\nfree_thresh: 0.196\n"
                                       "start: [1.0, 2.0, 0.0]\ngoal: [9.0, 2.0, 0.0]\n";
  return occupied;
}

TEST(Ros2RecordingTest, ADriveOnAGridMapIsARos2BagThatRos2sOwnDecoderReadsByteForByte) {
  ASSERT_TRUE(
      std::filesystem::exists(kBrowserDir + "/node_modules/@foxglove/rosmsg2-serialization"))
      << "npm packages missing: run deploy/install-deps.sh";
  const std::string dir = temp_path("ros2_recording");
  const std::string recordings = dir + "/recordings";
  std::filesystem::create_directories(recordings);
  const int occupied = write_room(dir);
  std::ofstream(dir + "/server.yaml")
      << "recording:\n  dir: " << recordings << "\n  profile: ros2\n  snapshot_hz: 20\n";
  ChildProcess server({kServer, "--config", dir + "/server.yaml", "--listen", "127.0.0.1:0",
                       "--metrics-listen", "off", "--store", test_store()});
  const std::string address = start_server(server);
  const ProcessResult made =
      run_process(kCtl + " --server " + address + " --json create-session --record --map " + dir +
                  "/room.yaml --turn-toward-safe-velocity");
  ASSERT_EQ(made.exit_code, 0) << made.err;
  const json created = json::parse(made.out);
  const std::string id = created["session_id"], token = created["token"];
  {
    ChildProcess robot({kRobot, "--server", address, "--session", id, "--token", token});
    ChildProcess station(
        {kStation, "--server", address, "--session", id, "--token", token, "--exit-at-goal"});
    ASSERT_EQ(station.wait(120'000), 0) << "the station reaches the goal";
  }
  ASSERT_EQ(
      run_process(kCtl + " --server " + address + " close " + id + " --token " + token).exit_code,
      0);
  const std::string file = recordings + "/" + id + ".mcap";
  const json replayed = replay_when_complete(kCtl, file);
  ASSERT_TRUE(replayed.value("complete", false)) << replayed.dump();

  const json bag = node("read_ros2_bag.mjs", file);
  ASSERT_TRUE(bag.contains("counts")) << bag.dump();
  // The profile, as rosbag2's MCAP plugin writes it.
  EXPECT_EQ(bag["profile"], "ros2");
  EXPECT_EQ(bag["messages"], bag["statistics_messages"]);
  for (const json& c : bag["channels"]) {
    EXPECT_EQ(c["encoding"], "cdr") << c.dump();
    EXPECT_TRUE(c["has_type_hash"].get<bool>()) << c.dump();
    EXPECT_EQ(bag["schemas"][c["schema"].get<std::string>()]["encoding"], "ros2msg");
    const json& qos = bag["qos"][c["topic"].get<std::string>()];
    ASSERT_TRUE(qos.is_array()) << c["topic"] << ": offered_qos_profiles " << qos.dump();
    EXPECT_EQ(qos[0]["history"], "keep_last");
    EXPECT_EQ(qos[0]["reliability"], "reliable");
    EXPECT_EQ(qos[0]["durability"], c["topic"] == "/map" ? "transient_local" : "volatile");
  }
  EXPECT_GE(bag["schemas"]["nav_msgs/msg/Odometry"]["dependencies"].get<int>(), 8)
      << "each schema carries the definitions it depends on";
  // Every message decoded with the file's own schemas and written again to the same bytes.
  EXPECT_EQ(bag["roundtrip_mismatches"], 0) << bag["first_mismatch"].dump();
  // The rosbag2 record: what `ros2 bag info` reads before the channels.
  EXPECT_EQ(bag["rosbag2_distro"], "jazzy");
  ASSERT_TRUE(bag["bag"].is_object()) << bag["bag_error"];
  EXPECT_TRUE(bag["bag"]["missing"].empty()) << bag["bag"]["missing"].dump();
  EXPECT_EQ(bag["bag"]["version"], 9);
  EXPECT_EQ(bag["bag"]["storage_identifier"], "mcap");
  EXPECT_EQ(bag["bag"]["message_count"], bag["messages"]);
  for (const json& t : bag["bag"]["topics"]) {
    EXPECT_EQ(t["count"], bag["counts"][t["name"].get<std::string>()]) << t.dump();
  }
  // The topics, and what they say.
  for (const char* topic : {"/odom", "/tf", "/cmd_vel", "/conav/force", "/conav/pilot",
                            "/conav/path", "/conav/tree", "/conav/obstacles", "/map"}) {
    EXPECT_GT(bag["counts"].value(topic, 0), 0) << topic;
  }
  EXPECT_EQ(bag["counts"]["/map"], 1);
  EXPECT_EQ(bag["counts"]["/odom"], bag["counts"]["/tf"]);
  EXPECT_EQ(bag["odom_frames"], json::array({"map", "base_link"}));
  EXPECT_EQ(bag["tf_children"], json::array({"map->base_link"}));
  EXPECT_TRUE(bag["odom_stamp_matches_log_time"].get<bool>());
  const json& odom = bag["odom_last"];
  EXPECT_LT(std::hypot(odom["x"].get<double>() - 9.0, odom["y"].get<double>() - 2.0), 0.5)
      << "the decoded /odom reaches the goal";
  EXPECT_EQ(bag["map"]["width"], 200);
  EXPECT_EQ(bag["map"]["height"], 120);
  EXPECT_NEAR(bag["map"]["resolution"].get<double>(), 0.05, 1e-6);
  EXPECT_EQ(bag["map"]["occupied"], occupied);
  EXPECT_EQ(bag["map"]["unknown"], 0);
  EXPECT_GT(bag["force_max"].get<double>(), 0.0);
  EXPECT_GT(bag["path_poses"].get<int>(), 2);
  EXPECT_GT(bag["tree_points"].get<int>(), 200);
  // conav-ctl replay reads the same file: the same counts, the goal reached.
  EXPECT_EQ(replayed["profile"], "ros2");
  EXPECT_EQ(replayed["messages"], bag["counts"]);
  ASSERT_FALSE(replayed["time_to_goal_s"].is_null()) << replayed.dump();
  EXPECT_GT(replayed["min_clearance_m"].get<double>(), 0.2) << "the robot (0.2 m) never touched";

  // Back to conav's profile: the states, commands and the grid come through.
  const std::string conav = dir + "/conav.mcap";
  const ProcessResult converted =
      run_process(kCtl + " convert " + file + " " + conav + " --profile conav");
  ASSERT_EQ(converted.exit_code, 0) << converted.err;
  const json back = json::parse(run_process(kCtl + " --json replay " + conav).out);
  EXPECT_EQ(back["profile"], "conav");
  EXPECT_EQ(back["messages"]["/robot/state"], bag["counts"]["/odom"]);
  EXPECT_EQ(back["messages"]["/pilot/guidance"], bag["counts"]["/conav/force"]);
  EXPECT_NEAR(back["min_clearance_m"].get<double>(), replayed["min_clearance_m"].get<double>(),
              1e-6)
      << "the same map (its grid included) and the same track";
  // Not a recording: one clear line, nothing written.
  const ProcessResult bad =
      run_process(kCtl + " convert " + dir + "/room.yaml " + dir + "/bad.mcap");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("room.yaml"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/bad.mcap"));
  server.signal(SIGTERM);
  EXPECT_EQ(server.wait(10'000), 0);
}

}  // namespace
}  // namespace conav::testing
