// The whole system as processes, for the device and slow-link tests.
#include "tests/integration/whole_system.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "server/core/geometry/scenario.h"
#include "tests/integration/process.h"

namespace conav::testing {
namespace {

using nlohmann::json;

const std::string kServer = CONAV_SERVER_PATH;
const std::string kCtl = CONAV_CTL_PATH;
const std::string kRobot = CONAV_ROBOT_PATH;
const std::string kStation = CONAV_STATION_PATH;
const std::string kSimHaptic = CONAV_SIM_HAPTIC_PATH;
const std::string kSimRobot = CONAV_SIM_ROBOT_PATH;
const std::string kRelay = CONAV_RELAY_PATH;
constexpr double kRobotRadiusM = 0.2;  ///< The default session's robot (conav-robot's base).

}  // namespace

WholeSystemRun run_whole_system(const Wiring& w) {
  WholeSystemRun run;
  // The server records the session: every robot state it was sent, with the map it used,
  // for the collision check at the end.
  const std::string recordings = temp_path("recordings");
  std::filesystem::create_directories(recordings);
  const std::string config = temp_path("server.yaml");
  {
    std::ofstream out(config);
    if (!w.server_config.empty()) out << std::ifstream(w.server_config).rdbuf() << "\n";
    out << "recording:\n  dir: " << recordings << "\n";
  }
  ChildProcess server({kServer, "--config", config, "--listen", "127.0.0.1:0", "--metrics-listen",
                       "off", "--store", test_store()});
  const std::string address = start_server(server);
  std::string where;
  if (!w.world.empty()) where = " --map " + w.world + " --start " + w.start + " --goal " + w.goal;
  if (!w.session_flags.empty()) where += " " + w.session_flags;
  const ProcessResult made =
      run_process(kCtl + " --server " + address +
                  " --json create-session --turn-toward-safe-velocity --record" + where);
  EXPECT_EQ(made.exit_code, 0) << made.err;
  const json j = json::parse(made.out);
  const std::string id = j["session_id"], token = j["token"], watch_token = j["watch_token"];
  ChildProcess watch({kCtl, "--server", address, "--json", "watch", id, "--token", watch_token});
  std::unique_ptr<ChildProcess> sim_robot, haptic;
  std::vector<std::string> robot_args{kRobot, "--server", address, "--session",
                                      id,     "--token",  token};
  if (w.dds_robot) {
    std::vector<std::string> sim_args{kSimRobot};
    robot_args.insert(robot_args.end(), {"--base", "dds"});
    // The odom frame starts at the session's start, as conav-robot assumes without TF.
    const geometry::Pose2 start = geometry::builtin_scenario("default").start;
    sim_args.insert(sim_args.end(),
                    {"--odom-origin", !w.start.empty() ? w.start
                                                       : std::to_string(start.x) + "," +
                                                             std::to_string(start.y) + "," +
                                                             std::to_string(start.theta)});
    if (w.drift_and_tf) {
      sim_args.insert(sim_args.end(),
                      {"--publish-tf", "--odom-drift", "0.03", "--odom-drift-rad", "0.02"});
      robot_args.insert(robot_args.end(), {"--pose-source", "tf"});
    }
    if (w.kidnap_after_m > 0.0) {
      sim_args.insert(sim_args.end(), {"--kidnap-after-m", std::to_string(w.kidnap_after_m)});
    }
    if (!w.world.empty()) {
      sim_args.insert(sim_args.end(), {"--world", w.world});
      robot_args.insert(robot_args.end(), {"--scan-topic", "/scan", "--map-topic", "/map"});
    }
    if (w.twist_stamped) {
      sim_args.insert(sim_args.end(), {"--cmd-vel-type", "twist-stamped"});
      robot_args.insert(robot_args.end(), {"--cmd-vel-type", "twist-stamped"});
    }
    sim_robot = std::make_unique<ChildProcess>(sim_args);
  }
  if (!w.robot_drive_log.empty()) {
    robot_args.insert(robot_args.end(), {"--drive-log", w.robot_drive_log});
  }
  ChildProcess robot(robot_args);
  std::unique_ptr<ChildProcess> relay;
  std::string station_server = address;
  if (w.use_relay) {
    std::vector<std::string> relay_args{kRelay, "--listen", "127.0.0.1:0", "--target", address};
    relay_args.insert(relay_args.end(), w.relay_args.begin(), w.relay_args.end());
    relay = std::make_unique<ChildProcess>(relay_args);
    const std::string listening = relay->read_line(5000);
    run.relay_lines.push_back(listening);
    station_server = listening.substr(listening.rfind(' ') + 1);
    for (int i = 0; i < 2; ++i) run.relay_lines.push_back(relay->read_line(200));
  }
  const auto started = std::chrono::steady_clock::now();
  std::vector<std::string> station_args{kStation, "--server", station_server, "--session",
                                        id,       "--token",  token,          "--exit-at-goal"};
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
  bool& at_goal = run.at_goal;
  for (int i = 0; i < 10 * w.timeout_s && !at_goal; ++i) {  // 10 Hz snapshots.
    const std::string line = watch.read_line(2000);
    if (line.empty()) break;
    const json snapshot = json::parse(line);
    at_goal = snapshot["info"]["state"] == "SESSION_STATE_AT_GOAL";
    for (const auto& e : snapshot.value("events", json::array())) run.events.push_back(e);
  }
  run.seconds_to_goal =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  EXPECT_TRUE(at_goal) << "the session reached its goal";
  for (std::string line; !(line = station.read_line(10000)).empty();) {
    run.station_lines.push_back(line);
  }
  EXPECT_EQ(station.wait(5000), 0) << "the station saw the goal";

  if (haptic) {
    haptic->signal(SIGTERM);
    EXPECT_EQ(haptic->wait(5000), 0);
  }
  robot.signal(SIGTERM);
  EXPECT_EQ(robot.wait(5000), 0);
  for (std::string line; !(line = robot.read_line(1000)).empty();) run.robot_lines.push_back(line);
  if (sim_robot) {
    sim_robot->signal(SIGTERM);
    EXPECT_EQ(sim_robot->wait(5000), 0);
    for (std::string line; !(line = sim_robot->read_line(1000)).empty();) {
      run.sim_robot_lines.push_back(line);
    }
  }
  if (relay) {
    relay->signal(SIGTERM);
    for (std::string line; !(line = relay->read_line(2000)).empty();)
      run.relay_lines.push_back(line);
    EXPECT_EQ(relay->wait(5000), 0);
  }
  watch.signal(SIGTERM);
  watch.wait(2000);
  server.signal(SIGTERM);
  EXPECT_EQ(server.wait(5000), 0);
  // No collision on the way: every robot state the server was sent (the recording has each
  // one, where the snapshots have a tenth), against the map the server used (the recording's,
  // not a copy here). Breaking it looks like: a graze between two 10 Hz snapshots passing.
  const ProcessResult replayed =
      run_process(kCtl + " --json replay " + recordings + "/" + id + ".mcap");
  EXPECT_EQ(replayed.exit_code, 0) << replayed.err;
  if (replayed.exit_code == 0) {
    const json summary = json::parse(replayed.out);
    EXPECT_TRUE(summary.value("complete", false)) << "the recording was closed";
    EXPECT_GT(summary["messages"].value("/robot/state", 0), 100) << summary.dump();
    if (summary["min_clearance_m"].is_number()) {
      run.min_clearance_m = summary["min_clearance_m"].get<double>() - kRobotRadiusM;
    } else {
      run.min_clearance_m = -1.0;  // No robot state recorded: nothing shows it clear.
    }
  }
  EXPECT_GT(run.min_clearance_m, 0.0) << "no collision on the way";
  std::fprintf(stderr, "whole system (dds robot %d, udp stylus %d): min clearance %.3f m\n",
               w.dds_robot, w.udp_stylus, run.min_clearance_m);
  return run;
}

}  // namespace conav::testing
