// A server SIGKILLed in the middle of a drive and started again on the same SQLite store:
// conav-robot and conav-station reconnect with the same session and token, the tree is
// regrown, the robot is held until the guidance is live, and it drives on to the goal.
#include <signal.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/integration/process.h"

namespace conav::testing {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

const std::string kServer = CONAV_SERVER_PATH;
const std::string kCtl = CONAV_CTL_PATH;
const std::string kRobot = CONAV_ROBOT_PATH;
const std::string kStation = CONAV_STATION_PATH;

double now_s() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }

/// The session list (conav-ctl --json list); an empty one when the server does not answer.
json list_sessions(const std::string& address) {
  const ProcessResult r = run_process(kCtl + " --server " + address + " --json list");
  if (r.exit_code != 0) return json::object({{"sessions", json::array()}});
  return json::parse(r.out);
}

/// Tree size for the run: 2,000 in the suite; CONAV_RESTART_NODES=20000 for the measurement
/// the README reports.
int tree_nodes() {
  const char* n = std::getenv("CONAV_RESTART_NODES");
  return n ? std::atoi(n) : 2000;
}

TEST(RestartTest, ASigkilledServerComesBackOnItsStoreAndTheRobotDrivesOnToTheGoal) {
  const std::string dir = temp_path("restart");
  std::filesystem::create_directories(dir);
  const std::string store = "sqlite://" + dir + "/sessions.db";
  const std::vector<std::string> server_args{kServer, "--metrics-listen", "off", "--store", store};
  auto with_listen = [&](const std::string& listen) {
    std::vector<std::string> a = server_args;
    a.insert(a.begin() + 1, {"--listen", listen});
    return a;
  };
  auto first = std::make_unique<ChildProcess>(with_listen("127.0.0.1:0"));
  const std::string address = start_server(*first);
  const int nodes = tree_nodes();
  const ProcessResult made = run_process(
      kCtl + " --server " + address +
      " --json create-session --turn-toward-safe-velocity --nodes " + std::to_string(nodes));
  ASSERT_EQ(made.exit_code, 0) << made.err;
  const json created = json::parse(made.out);
  const std::string id = created["session_id"], token = created["token"];
  const std::string drive_log = dir + "/drive.jsonl";
  ChildProcess robot(
      {kRobot, "--server", address, "--session", id, "--token", token, "--drive-log", drive_log});
  ChildProcess station(
      {kStation, "--server", address, "--session", id, "--token", token, "--exit-at-goal"});

  // Drive until a third of the way (x from 1 to 9), then take the list the kill must keep.
  json before;
  for (int i = 0; i < 600; ++i) {
    before = list_sessions(address);
    if (!before["sessions"].empty() &&
        before["sessions"][0]["robot_pose"]["x_m"].get<double>() > 3.5) {
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_EQ(before["sessions"].size(), 1u);
  const json was = before["sessions"][0];
  ASSERT_EQ(was["state"], "SESSION_STATE_READY");
  ASSERT_GT(was["robot_pose"]["x_m"].get<double>(), 3.5) << "the robot drove before the kill";
  // Let the store catch up with the pose listed (its writer runs every 100 ms).
  std::this_thread::sleep_for(std::chrono::milliseconds(250));

  const double killed_at = now_s();
  first->signal(SIGKILL);
  EXPECT_EQ(first->wait(5000), -1);
  first.reset();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // Down a moment.
  const double restarted_at = now_s();
  ChildProcess second(with_listen(address));
  ASSERT_EQ(start_server(second), address);

  // The same session comes back: planning while its tree regrows, then as it was.
  json after;
  double ready_at = 0.0;
  for (int i = 0; i < 3000 && ready_at == 0.0; ++i) {
    after = list_sessions(address);
    if (!after["sessions"].empty() && after["sessions"][0]["state"] == "SESSION_STATE_READY") {
      ready_at = now_s();
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  ASSERT_GT(ready_at, 0.0) << after.dump();
  ASSERT_EQ(after["sessions"].size(), 1u);
  const json is = after["sessions"][0];
  EXPECT_EQ(is["session_id"], was["session_id"]);
  EXPECT_EQ(is["tree_nodes"], was["tree_nodes"]) << "the same tree, regrown";
  EXPECT_EQ(is["path_id"], was["path_id"]) << "the same path";
  EXPECT_NEAR(is["robot_pose"]["x_m"].get<double>(), was["robot_pose"]["x_m"].get<double>(), 0.6)
      << "the pose the store had (the robot coasts to a stop after the kill)";

  // The robot and the station found it again, with the same credentials, and finish the drive.
  std::vector<std::string> station_lines;
  for (std::string line; !(line = station.read_line(90'000)).empty();) {
    station_lines.push_back(line);
  }
  EXPECT_EQ(station.wait(10'000), 0) << "the station saw the goal";
  const json done = list_sessions(address);
  ASSERT_EQ(done["sessions"].size(), 1u);
  EXPECT_EQ(done["sessions"][0]["state"], "SESSION_STATE_AT_GOAL");
  robot.signal(SIGTERM);
  EXPECT_EQ(robot.wait(5000), 0);

  // From the robot's drive log: no motion from the kill until the guidance was live again.
  std::ifstream in(drive_log);
  double last_moving_before = 0.0, first_moving_after = 0.0;
  int held = 0, after_restart = 0;
  for (std::string line; std::getline(in, line);) {
    const json d = json::parse(line);
    const double t = d["t_s"];
    const bool moving = std::abs(d["speed_mps"].get<double>()) > 1e-9 ||
                        std::abs(d["yaw_rate_radps"].get<double>()) > 1e-9;
    if (t < killed_at) {
      if (moving) last_moving_before = t;
      continue;
    }
    ++after_restart;
    if (d["held"].get<bool>()) {
      ++held;
      EXPECT_FALSE(moving) << "a held robot is told zero twist";
    }
    if (moving && first_moving_after == 0.0) first_moving_after = t;
  }
  ASSERT_GT(last_moving_before, 0.0);
  ASSERT_GT(first_moving_after, 0.0) << after_restart << " commands after the restart";
  EXPECT_GT(first_moving_after, restarted_at) << "nothing drove it while the server was down";
  EXPECT_GE(first_moving_after, ready_at - 0.05) << "nor before the regrown guidance was live";
  std::fprintf(stderr,
               "restart (%d nodes): down %.3f s; server start to ready %.3f s; zero twist at "
               "the robot %.3f s (kill to the first moving command: %.3f s); %d held commands\n",
               nodes, restarted_at - killed_at, ready_at - restarted_at,
               first_moving_after - last_moving_before, first_moving_after - killed_at, held);
}

TEST(RestartTest, AStoreThatCannotBeOpenedIsAOneLineErrorAtStart) {
  const ProcessResult r = run_process(kServer +
                                      " --listen 127.0.0.1:0 --metrics-listen off --store "
                                      "sqlite:///nonexistent-conav-dir/s.db");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("conav-server: error: store: cannot open the SQLite store "
                       "/nonexistent-conav-dir/s.db"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  const ProcessResult pg = run_process(
      kServer +
      " --listen 127.0.0.1:0 --metrics-listen off --store postgresql://conav@127.0.0.1:9/x");
  EXPECT_EQ(pg.exit_code, 2);
  EXPECT_NE(pg.err.find("conav-server: error: store: postgresql://conav@127.0.0.1:9/x"),
            std::string::npos)
      << pg.err;
}

}  // namespace
}  // namespace conav::testing
