// conav-robot and conav-station as real processes: the fail-safes.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "devices/dds/ros2_conversions.h"
#include "devices/dds/ros2_entities.h"
#include "ros2_messages.h"
#include "server/config/map_yaml.h"
#include "server/core/geometry/distance_field.h"
#include "server/core/geometry/scenario.h"
#include "tests/integration/process.h"
#include "tests/integration/whole_system.h"

namespace conav::testing {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

const std::string kServer = CONAV_SERVER_PATH;
const std::string kCtl = CONAV_CTL_PATH;
const std::string kRobot = CONAV_ROBOT_PATH;
const std::string kStation = CONAV_STATION_PATH;

/// CLOCK_MONOTONIC, the clock conav-robot stamps its lines with (steady_clock).
double monotonic_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct TwistLine {
  double t = 0.0;
  double v = 0.0;
  double w = 0.0;
  std::string why;
};

/// The next "twist" line of conav-robot, or nothing within the timeout.
std::optional<TwistLine> next_twist(ChildProcess& robot, int timeout_ms) {
  const std::string line = robot.read_line(timeout_ms);
  TwistLine t;
  char why[32] = {0};
  if (std::sscanf(line.c_str(), "conav-robot: t=%lf twist %lf %lf (%31[^)])", &t.t, &t.v, &t.w,
                  why) != 4) {
    return std::nullopt;
  }
  t.why = why;
  return t;
}

/// Reads twist lines until one that moves (the robot is being driven).
bool wait_moving(ChildProcess& robot) {
  for (int i = 0; i < 20; ++i) {
    const auto t = next_twist(robot, 5000);
    if (!t) return false;
    if (t->v != 0.0 || t->w != 0.0) return true;
  }
  return false;
}

/// Reads twist lines until a stopped one; its time.
std::optional<double> wait_stopped(ChildProcess& robot) {
  for (int i = 0; i < 20; ++i) {
    const auto t = next_twist(robot, 3000);
    if (!t) return std::nullopt;
    if (t->v == 0.0 && t->w == 0.0) return t->t;
  }
  return std::nullopt;
}

/// Where conav-sim-robot said at its exit the robot really is, and where its odometry alone
/// would put it.
bool sim_robot_end(const WholeSystemRun& run, geometry::Pose2* truth, geometry::Pose2* odometry) {
  bool found = false;
  for (const std::string& line : run.sim_robot_lines) {
    found |= std::sscanf(line.c_str(),
                         "conav-sim-robot: true pose %lf %lf %lf; by odometry alone %lf %lf %lf",
                         &truth->x, &truth->y, &truth->theta, &odometry->x, &odometry->y,
                         &odometry->theta) == 6;
  }
  return found;
}

struct Session {
  std::string id, token;
};

Session create_session(const std::string& address) {
  const ProcessResult r = run_process(kCtl + " --server " + address + " --json create-session");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  return {j["session_id"], j["token"]};
}

TEST(DevicesProcessTest, KillingTheStationStopsTheRobotWithin300Ms) {
  ChildProcess server(
      {kServer, "--listen", "127.0.0.1:0", "--metrics-listen", "off", "--store", test_store()});
  const std::string address = start_server(server);
  const Session s = create_session(address);
  ChildProcess robot({kRobot, "--server", address, "--session", s.id, "--token", s.token});
  ChildProcess station({kStation, "--server", address, "--session", s.id, "--token", s.token});
  ASSERT_TRUE(wait_moving(robot)) << "the station's commands reach the base";
  const double killed = monotonic_s();
  station.signal(SIGKILL);
  const auto stopped = wait_stopped(robot);
  ASSERT_TRUE(stopped.has_value());
  EXPECT_LT(*stopped - killed, 0.300) << "zero twist " << (*stopped - killed) * 1e3 << " ms after";
  EXPECT_GT(*stopped - killed, 0.0) << "it stopped because the station died, not before";
  ::testing::Test::RecordProperty("station_kill_to_zero_twist_ms",
                                  std::to_string((*stopped - killed) * 1e3));
  std::fprintf(stderr, "station killed -> zero twist: %.0f ms\n", (*stopped - killed) * 1e3);
  station.wait(2000);
  robot.signal(SIGTERM);
  EXPECT_EQ(robot.wait(5000), 0);
  server.signal(SIGTERM);
  EXPECT_EQ(server.wait(5000), 0);
}

TEST(DevicesProcessTest, KillingTheServerStopsTheRobotWithin300MsAndItReconnects) {
  const std::string store = test_store();
  ChildProcess server(
      {kServer, "--listen", "127.0.0.1:0", "--metrics-listen", "off", "--store", store});
  const std::string address = start_server(server);
  const Session s = create_session(address);
  ChildProcess robot({kRobot, "--server", address, "--session", s.id, "--token", s.token});
  ChildProcess station({kStation, "--server", address, "--session", s.id, "--token", s.token});
  ASSERT_TRUE(wait_moving(robot));
  const double killed = monotonic_s();
  server.signal(SIGKILL);
  server.wait(2000);
  const auto stopped = wait_stopped(robot);
  ASSERT_TRUE(stopped.has_value());
  EXPECT_LT(*stopped - killed, 0.300) << "zero twist " << (*stopped - killed) * 1e3 << " ms after";
  EXPECT_GT(*stopped - killed, 0.0);
  std::fprintf(stderr, "server killed -> zero twist: %.0f ms\n", (*stopped - killed) * 1e3);
  // The server comes back on the same port and store: the robot's retries reach it and find
  // the session again (conav_restart_test.cc follows such a drive to the goal).
  // Breaking it looks like: the base never moving again (the robot or the station given up,
  // or retrying without finding the session the store kept).
  ChildProcess again({kServer, "--listen", address, "--metrics-listen", "off", "--store", store});
  ASSERT_EQ(start_server(again), address);
  EXPECT_TRUE(wait_moving(robot)) << "the robot reconnected to its session and is driven again";
  robot.signal(SIGTERM);
  EXPECT_EQ(robot.wait(5000), 0) << "it exits cleanly while retrying";
  station.signal(SIGTERM);
  station.wait(5000);
  again.signal(SIGTERM);
  EXPECT_EQ(again.wait(5000), 0);
}

TEST(DevicesProcessTest, TheWholeSystemDrivesTheRobotToTheGoalWithoutCollision) {
  const WholeSystemRun run = run_whole_system({});
  EXPECT_TRUE(run.at_goal);
  EXPECT_GT(run.min_clearance_m, 0.0);
}

TEST(DevicesProcessTest, ThroughDdsAndUdpTooAndMalformedDatagramsAreCountedNotActedOn) {
  ::setenv("CYCLONEDDS_URI", "file://" CONAV_SOURCE_DIR "/deploy/cyclonedds.xml", 1);
  Wiring w;
  w.dds_robot = true;
  w.udp_stylus = true;
  w.junk_datagrams = 5;
  const std::string last = run_whole_system(w).station_lines.back();
  unsigned long long accepted = 0, malformed = 0, reordered = 0, stale = 0;
  ASSERT_EQ(std::sscanf(last.c_str(),
                        "conav-station: stylus datagrams accepted %llu, malformed %llu, reordered "
                        "%llu, stale %llu",
                        &accepted, &malformed, &reordered, &stale),
            4)
      << last;
  EXPECT_GE(malformed, 5u) << "the junk was counted";
  EXPECT_GT(accepted, 1000u);
}

// With TwistStamped on /cmd_vel: the simulated base acts only on commands stamped within its
// 500 ms timeout (as Jazzy's diff_drive_controller), so an unstamped or badly stamped command
// never moves it and the run times out. And with odometry that drifts, the pose from TF:
// where the robot really ends is where the session thought it was (at the goal), while its
// odometry alone would put it far off. Breaking it looks like: the robot steered on the drifted
// odometry (the true pose away from the goal), or a drift too small to tell the two apart.
TEST(DevicesProcessTest, WithBothDevicesOnDdsStampedTwistsAndThePoseFromTf) {
  ::setenv("CYCLONEDDS_URI", "file://" CONAV_SOURCE_DIR "/deploy/cyclonedds.xml", 1);
  Wiring w;
  w.dds_robot = true;
  w.dds_stylus = true;
  w.twist_stamped = true;
  w.drift_and_tf = true;
  const WholeSystemRun run = run_whole_system(w);
  ASSERT_TRUE(run.at_goal);
  geometry::Pose2 truth, by_odometry;
  ASSERT_TRUE(sim_robot_end(run, &truth, &by_odometry))
      << ::testing::PrintToString(run.sim_robot_lines);
  const geometry::Pose2 goal = geometry::builtin_scenario("default").goal;
  EXPECT_LT(std::hypot(truth.x - goal.x, truth.y - goal.y), 0.3) << "really at the goal";
  EXPECT_GT(std::hypot(by_odometry.x - truth.x, by_odometry.y - truth.y), 0.5)
      << "the odometry alone is far off";
  std::fprintf(stderr, "true end %.3f %.3f; odometry alone %.3f %.3f\n", truth.x, truth.y,
               by_odometry.x, by_odometry.y);
}

// The whole system in a building (the README's office drive): from the lower first room of
// deploy/maps/office.yaml out through its door, along the corridor past the column and in
// through the next room's door on the other side, on the pose TF gives (drifting odometry, a
// localizer correcting it) and TwistStamped, the laser seeing the walls (which stay the map's)
// and, 5 m in, the robot kidnapped 0.7 m back: the localizer relocalizes it, the session is
// told, and the drive goes on to the goal. Breaking it looks like: a wall grazed (the
// recording's clearance against the grid), the goal never reached, or no relocalization told.
TEST(DevicesProcessTest, InAnOfficeFromRoomToRoomThroughDoorsOnTheTfPoseThroughAKidnapping) {
  ::setenv("CYCLONEDDS_URI", "file://" CONAV_SOURCE_DIR "/deploy/cyclonedds.xml", 1);
  Wiring w;
  w.dds_robot = true;
  w.twist_stamped = true;
  w.drift_and_tf = true;
  w.world = CONAV_SOURCE_DIR "/deploy/maps/office.yaml";
  w.start = "4,2,1.5708";
  w.goal = "12,16,1.5708";
  w.session_flags = "--cbf-model lookahead";  // deploy/office-drive.sh's: a unicycle's CBF.
  w.server_config = CONAV_SOURCE_DIR "/deploy/server-building.yaml";
  w.kidnap_after_m = 5.0;
  w.timeout_s = 150;
  const WholeSystemRun run = run_whole_system(w);
  ASSERT_TRUE(run.at_goal);
  const auto said = [](const std::vector<std::string>& lines, const std::string& what) {
    return std::count_if(lines.begin(), lines.end(),
                         [&](const std::string& l) { return l.find(what) != std::string::npos; });
  };
  EXPECT_EQ(said(run.sim_robot_lines, "conav-sim-robot: kidnapped after"), 1)
      << ::testing::PrintToString(run.sim_robot_lines);
  EXPECT_EQ(said(run.robot_lines, "conav-robot: relocalized"), 1)
      << ::testing::PrintToString(run.robot_lines);
  EXPECT_EQ(said(run.events, "relocalized"), 1) << ::testing::PrintToString(run.events);
  EXPECT_EQ(said(run.robot_lines, "conav-robot: /map uploaded as map map-"), 1)
      << "the simulated robot's /map: " << ::testing::PrintToString(run.robot_lines);
  EXPECT_EQ(said(run.robot_lines, "(660 x 460 cells, 0.05 m)"), 1);
  unsigned long long circles = 0, as_map = 0, on_walls = 0;
  for (const std::string& line : run.robot_lines) {
    const auto at = line.find("refused as malformed; ");
    if (at != std::string::npos) {
      std::sscanf(line.c_str() + at,
                  "refused as malformed; %llu circles, %llu of them the map's own; %llu", &circles,
                  &as_map, &on_walls);
    }
  }
  std::fprintf(stderr,
               "office: the laser's circles %llu (the map's own %llu), %llu returns on walls\n",
               circles, as_map, on_walls);
  EXPECT_GT(on_walls, 10000U) << "the laser saw the walls: "
                              << ::testing::PrintToString(run.robot_lines);
  // Unmasked, 169 of 935 circles in one run were the walls' and not dropped as the map's. A
  // few can stay: scans placed on the old pose between the kidnapping and the localizer's
  // correction see the walls where the map has none.
  EXPECT_LE(circles - as_map, 5U) << "the walls' returns are masked";
  geometry::Pose2 truth, by_odometry;
  ASSERT_TRUE(sim_robot_end(run, &truth, &by_odometry));
  EXPECT_LT(std::hypot(truth.x - 12.0, truth.y - 16.0), 0.3) << "really at the goal";
  std::fprintf(stderr, "office: %.1f s to the goal, min clearance %.3f m to the grid\n",
               run.seconds_to_goal, run.min_clearance_m);
}

// The robot's map, published by "map_server" before conav-robot starts (transient local),
// goes up to the server and comes back cell for cell; a malformed one is refused, not sent.
TEST(DevicesProcessTest, TheRobotsMapFromItsTopicIsUploadedAndComesBackCellForCell) {
  ::setenv("CYCLONEDDS_URI", "file://" CONAV_SOURCE_DIR "/deploy/cyclonedds.xml", 1);
  using namespace devices::dds;
  const dds_entity_t p = checked(dds_create_participant(DDS_DOMAIN_DEFAULT, nullptr, nullptr), "p");
  const dds_entity_t w =
      make_map_writer(p, make_ros_topic(p, &nav_msgs_msg_dds__OccupancyGrid__desc, "/t_map_proc"));
  geometry::OccupancyGrid g;
  g.width = 300;
  g.height = 200;
  g.resolution_m = 0.05;
  g.origin = {-2.0, -1.0, 0.1};
  g.cells.assign(std::size_t{g.width} * g.height, 0);
  for (std::size_t i = 0; i < g.cells.size(); i += 7) g.cells[i] = i % 3 == 0 ? 100 : 255;
  const std::string frame = "map";
  const nav_msgs_msg_dds__OccupancyGrid_ m = to_ros(g, frame);
  dds_write(w, &m);

  ChildProcess server(
      {kServer, "--listen", "127.0.0.1:0", "--metrics-listen", "off", "--store", test_store()});
  const std::string address = start_server(server);
  const Session s = create_session(address);
  ChildProcess robot({kRobot, "--server", address, "--session", s.id, "--token", s.token,
                      "--map-topic", "/t_map_proc"});
  std::string id, line;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (id.empty() && std::chrono::steady_clock::now() < deadline) {
    line = robot.read_line(1000);
    char got[64] = {0};
    if (std::sscanf(line.c_str(), "conav-robot: /t_map_proc uploaded as map %63s", got) == 1) {
      id = got;
      EXPECT_THAT(line, HasSubstr("(300 x 200 cells, 0.05 m)"));
    }
  }
  ASSERT_FALSE(id.empty()) << "no upload line; last: " << line;
  const std::string pgm = temp_path("robot_map.pgm");
  const ProcessResult back =
      run_process(kCtl + " --server " + address + " get-map " + id + " --pgm " + pgm);
  ASSERT_EQ(back.exit_code, 0) << back.err;
  const config::MapDocument doc = config::load_map_file(pgm.substr(0, pgm.size() - 3) + "yaml");
  ASSERT_TRUE(doc.map.grid);
  EXPECT_EQ(doc.map.grid->grid().cells, g.cells);
  EXPECT_EQ(doc.map.grid->grid().resolution_m, 0.05);
  EXPECT_NEAR(doc.map.grid->grid().origin.theta, 0.1, 1e-9);

  nav_msgs_msg_dds__OccupancyGrid_ bad = to_ros(g, frame);
  bad.data._length = 10;  // Not 300 x 200.
  dds_write(w, &bad);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // Delivery; then the count.
  robot.signal(SIGTERM);
  std::string summary;
  for (int i = 0; i < 200 && summary.empty(); ++i) {
    line = robot.read_line(2000);
    if (line.find("/t_map_proc: ") != std::string::npos) summary = line;
    if (line.empty()) break;
  }
  EXPECT_THAT(summary, HasSubstr("1 maps uploaded, 0 failed, 1 refused"));
  EXPECT_EQ(robot.wait(5000), 0);
  dds_delete(p);
}

TEST(DevicesProcessTest, ARobotCutOffFromALiveServerStopsReconnectsAndResumes) {
  ChildProcess server(
      {kServer, "--listen", "127.0.0.1:0", "--metrics-listen", "off", "--store", test_store()});
  const std::string address = start_server(server);
  const Session s = create_session(address);
  TcpProxy proxy(address);  // The robot's network path; the station talks to the server directly.
  ChildProcess robot({kRobot, "--server", proxy.address(), "--session", s.id, "--token", s.token});
  ChildProcess station({kStation, "--server", address, "--session", s.id, "--token", s.token});
  ASSERT_TRUE(wait_moving(robot));
  const double cut = monotonic_s();
  proxy.cut(std::chrono::milliseconds(1000));  // Down for a second, then back.
  const auto stopped = wait_stopped(robot);
  ASSERT_TRUE(stopped.has_value());
  EXPECT_LT(*stopped - cut, 0.300) << "the deadman, with the server still up";
  ASSERT_TRUE(wait_moving(robot)) << "it reconnected to the same session and drives again";
  std::fprintf(stderr, "link cut -> zero twist %.0f ms; resumed\n", (*stopped - cut) * 1e3);
  station.signal(SIGTERM);
  station.wait(5000);
  robot.signal(SIGTERM);
  EXPECT_EQ(robot.wait(5000), 0);
  server.signal(SIGTERM);
  EXPECT_EQ(server.wait(5000), 0);
}

TEST(DevicesProcessTest, BadArgumentsAreOneLineErrors) {
  const ProcessResult robot = run_process(kRobot + " --session x --token y --base lidar");
  EXPECT_EQ(robot.exit_code, 2);
  EXPECT_THAT(robot.err, HasSubstr("--base"));
  const ProcessResult station =
      run_process(kStation + " --server 127.0.0.1:1 --session x --token y");
  EXPECT_EQ(station.exit_code, 2);
  EXPECT_THAT(station.err, HasSubstr("no conav-server answers"));
}

// Breaking it looks like: the station looping for ever on "stream ended (CANCELLED ...);
// reconnecting", the server's NOT_FOUND or UNAUTHENTICATED lost to its own cancel (the
// `timeout` then ends it with 124).
TEST(DevicesProcessTest, ClientsGivenAWrongSessionOrTokenSayTheServersAnswerAndStop) {
  ChildProcess server(
      {kServer, "--listen", "127.0.0.1:0", "--metrics-listen", "off", "--store", test_store()});
  const std::string address = start_server(server);
  const Session s = create_session(address);
  const auto run = [&](const std::string& program, const std::string& session,
                       const std::string& token) {
    return run_process("timeout 60 " + program + " --server " + address + " --session " + session +
                       " --token " + token);
  };
  for (const std::string& program : {kStation, kRobot}) {
    const ProcessResult unknown = run(program, "s-no-such-session", s.token);
    EXPECT_EQ(unknown.exit_code, 2) << program << ": " << unknown.err;
    EXPECT_THAT(unknown.err, HasSubstr("NOT_FOUND")) << program;
    EXPECT_THAT(unknown.err, ::testing::Not(HasSubstr("reconnecting"))) << program;
    const ProcessResult wrong = run(program, s.id, "not-the-token");
    EXPECT_EQ(wrong.exit_code, 2) << program << ": " << wrong.err;
    EXPECT_THAT(wrong.err, HasSubstr("UNAUTHENTICATED")) << program;
    EXPECT_THAT(wrong.err, ::testing::Not(HasSubstr("reconnecting"))) << program;
  }
  server.signal(SIGTERM);
  EXPECT_EQ(server.wait(5000), 0);
}

}  // namespace
}  // namespace conav::testing
