// conav-robot and conav-station as real processes: the fail-safes.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/integration/process.h"

namespace conav::testing {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

const std::string kServer = CONAV_SERVER_PATH;
const std::string kCtl = CONAV_CTL_PATH;
const std::string kRobot = CONAV_ROBOT_PATH;
const std::string kStation = CONAV_STATION_PATH;
const std::string kSimHaptic = CONAV_SIM_HAPTIC_PATH;
const std::string kSimRobot = CONAV_SIM_ROBOT_PATH;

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
  ChildProcess server({kServer, "--listen", "127.0.0.1:0", "--metrics-listen", "off"});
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
  ChildProcess server({kServer, "--listen", "127.0.0.1:0", "--metrics-listen", "off"});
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
  // The server comes back on the same port: the robot's retries reach it (the new server
  // has no such session: sessions are not persisted, so it is told NOT_FOUND and keeps trying).
  ChildProcess again({kServer, "--listen", address, "--metrics-listen", "off"});
  ASSERT_EQ(start_server(again), address);
  const Session fresh = create_session(address);
  EXPECT_FALSE(fresh.id.empty());
  robot.signal(SIGTERM);
  EXPECT_EQ(robot.wait(5000), 0) << "it exits cleanly while retrying";
  station.signal(SIGTERM);
  station.wait(5000);
  again.signal(SIGTERM);
  EXPECT_EQ(again.wait(5000), 0);
}

/// How the robot and the stylus are attached in a whole-system run.
struct Wiring {
  bool dds_robot = false;   ///< conav-sim-robot <-DDS-> conav-robot, else an in-process base.
  bool udp_stylus = false;  ///< conav-sim-haptic <-UDP-> conav-station, else in-process.
  bool dds_stylus = false;  ///< conav-sim-haptic <-DDS-> conav-station.
  int junk_datagrams = 0;   ///< Sent to the station's UDP port before the device starts.
};

/// Runs server, robot and station (and the device processes the wiring asks for) until the
/// station reports the goal; checks the clearance along the way from Watch snapshots. Returns
/// the station's last line.
std::string run_whole_system(const Wiring& w) {
  ChildProcess server({kServer, "--listen", "127.0.0.1:0", "--metrics-listen", "off"});
  const std::string address = start_server(server);
  const ProcessResult made = run_process(kCtl + " --server " + address +
                                         " --json create-session --turn-toward-safe-velocity");
  EXPECT_EQ(made.exit_code, 0) << made.err;
  const json j = json::parse(made.out);
  const std::string id = j["session_id"], token = j["token"], watch_token = j["watch_token"];
  ChildProcess watch({kCtl, "--server", address, "--json", "watch", id, "--token", watch_token});
  std::unique_ptr<ChildProcess> sim_robot, haptic;
  std::vector<std::string> robot_args{kRobot, "--server", address, "--session",
                                      id,     "--token",  token};
  if (w.dds_robot) {
    sim_robot = std::make_unique<ChildProcess>(std::vector<std::string>{kSimRobot});
    robot_args.insert(robot_args.end(), {"--base", "dds"});
  }
  ChildProcess robot(robot_args);
  std::vector<std::string> station_args{kStation, "--server", address, "--session",
                                        id,       "--token",  token,   "--exit-at-goal"};
  if (w.udp_stylus)
    station_args.insert(station_args.end(), {"--device", "udp", "--udp-listen", "127.0.0.1:0"});
  if (w.dds_stylus) station_args.insert(station_args.end(), {"--device", "dds"});
  ChildProcess station(station_args);
  if (w.dds_stylus) {
    haptic =
        std::make_unique<ChildProcess>(std::vector<std::string>{kSimHaptic, "--transport", "dds"});
  }
  if (w.udp_stylus) {
    const std::string announce = station.read_line(5000);
    unsigned port = 0;
    EXPECT_EQ(std::sscanf(announce.c_str(), "conav-station: udp listening on %u", &port), 1)
        << announce;
    const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(static_cast<std::uint16_t>(port));
    ::inet_pton(AF_INET, "127.0.0.1", &to.sin_addr);
    for (int i = 0; i < w.junk_datagrams; ++i) {
      const char junk[] = "junk junk junk";
      ::sendto(fd, junk, sizeof(junk), 0, reinterpret_cast<sockaddr*>(&to), sizeof(to));
    }
    ::close(fd);
    haptic = std::make_unique<ChildProcess>(
        std::vector<std::string>{kSimHaptic, "--station", "127.0.0.1:" + std::to_string(port)});
  }
  // The default map's obstacles: the robot (radius 0.2 m) must keep clear of them.
  const std::vector<std::array<double, 3>> obstacles{
      {3.0, 5.2, 0.7}, {5.0, 4.5, 0.6}, {7.0, 5.4, 0.7}, {2.5, 2.5, 0.6}, {5.0, 2.2, 0.7},
      {7.5, 2.8, 0.6}, {2.8, 7.6, 0.6}, {5.2, 7.2, 0.7}, {7.4, 7.8, 0.6}};
  double min_clearance = 1e9;
  bool at_goal = false;
  for (int i = 0; i < 900 && !at_goal; ++i) {  // 10 Hz snapshots: at most 90 s.
    const std::string line = watch.read_line(2000);
    if (line.empty()) break;
    const json snap = json::parse(line);
    const json& pose = snap["info"]["robot_pose"];
    for (const auto& o : obstacles) {
      min_clearance = std::min(min_clearance, std::hypot(pose["x_m"].get<double>() - o[0],
                                                         pose["y_m"].get<double>() - o[1]) -
                                                  o[2] - 0.2);
    }
    at_goal = snap["info"]["state"] == "SESSION_STATE_AT_GOAL";
  }
  EXPECT_TRUE(at_goal) << "the session reached its goal";
  EXPECT_GT(min_clearance, 0.0) << "no collision on the way";
  std::string last;
  for (std::string line; !(line = station.read_line(10000)).empty();) last = line;
  EXPECT_EQ(station.wait(5000), 0) << "the station saw the goal";
  std::fprintf(stderr, "whole system (dds robot %d, udp stylus %d): min clearance %.3f m\n",
               w.dds_robot, w.udp_stylus, min_clearance);
  if (haptic) {
    haptic->signal(SIGTERM);
    EXPECT_EQ(haptic->wait(5000), 0);
  }
  robot.signal(SIGTERM);
  EXPECT_EQ(robot.wait(5000), 0);
  if (sim_robot) {
    sim_robot->signal(SIGTERM);
    EXPECT_EQ(sim_robot->wait(5000), 0);
  }
  watch.signal(SIGTERM);
  watch.wait(2000);
  server.signal(SIGTERM);
  EXPECT_EQ(server.wait(5000), 0);
  return last;
}

TEST(DevicesProcessTest, TheWholeSystemDrivesTheRobotToTheGoalWithoutCollision) {
  run_whole_system({});
}

TEST(DevicesProcessTest, ThroughDdsAndUdpTooAndMalformedDatagramsAreCountedNotActedOn) {
  ::setenv("CYCLONEDDS_URI", "file://" CONAV_SOURCE_DIR "/deploy/cyclonedds.xml", 1);
  Wiring w;
  w.dds_robot = true;
  w.udp_stylus = true;
  w.junk_datagrams = 5;
  const std::string last = run_whole_system(w);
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

TEST(DevicesProcessTest, WithBothDevicesOnDds) {
  ::setenv("CYCLONEDDS_URI", "file://" CONAV_SOURCE_DIR "/deploy/cyclonedds.xml", 1);
  Wiring w;
  w.dds_robot = true;
  w.dds_stylus = true;
  run_whole_system(w);
}

TEST(DevicesProcessTest, ARobotCutOffFromALiveServerStopsReconnectsAndResumes) {
  ChildProcess server({kServer, "--listen", "127.0.0.1:0", "--metrics-listen", "off"});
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

}  // namespace
}  // namespace conav::testing
