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

#include "server/store/open_store.h"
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

/// conav-robot's lines "t=T twist V W (WHY)": what its base was told (the deadman's and the
/// stale odometry's zeros included), at each change.
struct BaseTwist {
  double t = 0.0;
  bool moving = false;
  std::string why;
};
std::vector<BaseTwist> base_twists(const std::vector<std::string>& lines) {
  std::vector<BaseTwist> out;
  for (const std::string& l : lines) {
    BaseTwist b;
    double v = 0.0, w = 0.0;
    char why[32] = {0};
    if (std::sscanf(l.c_str(), "conav-robot: t=%lf twist %lf %lf (%31[^)])", &b.t, &v, &w, why) ==
        4) {
      b.moving = v != 0.0 || w != 0.0;
      b.why = why;
      out.push_back(b);
    }
  }
  return out;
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
  // Wait for the store to hold the pose listed (its writer runs every 100 ms): read it.
  {
    const auto reader = store::open_store(store);
    const double listed_x = was["robot_pose"]["x_m"].get<double>();
    double stored_x = 0.0;
    for (int i = 0; i < 500 && stored_x < listed_x; ++i) {
      if (const auto r = reader->load_session(id)) stored_x = r->robot_pose.x;
      if (stored_x < listed_x) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ASSERT_GE(stored_x, listed_x) << "the store caught up with the listed pose";
  }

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
  // When the restarted server's guidance went live, on its clock (the steady clock all the
  // processes here share): exact, where the poll above only knows "by then".
  const double live_at = is.value("ready_stamp_s", 0.0);
  ASSERT_GT(live_at, restarted_at);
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
  std::vector<std::string> robot_lines;
  for (std::string line; !(line = robot.read_line(5000)).empty();) robot_lines.push_back(line);
  EXPECT_EQ(robot.wait(5000), 0);

  // From the robot's drive log: a held robot is told zero twist.
  std::ifstream in(drive_log);
  int held = 0;
  for (std::string line; std::getline(in, line);) {
    const json d = json::parse(line);
    const bool moving = std::abs(d["speed_mps"].get<double>()) > 1e-9 ||
                        std::abs(d["yaw_rate_radps"].get<double>()) > 1e-9;
    if (d["t_s"].get<double>() >= killed_at && d["held"].get<bool>()) {
      ++held;
      EXPECT_FALSE(moving) << "a held robot is told zero twist: " << line;
    }
  }
  // At the base: what it was told, the deadman included. Breaking it looks like: the base
  // still moving 0.3 s after the kill (no deadman), moving while the server was down (a stale
  // command acted on), or moving before the restarted server's guidance was live (the regrow
  // not waited for).
  std::optional<double> stopped_at, moving_again_at;
  for (const BaseTwist& b : base_twists(robot_lines)) {
    if (b.t < killed_at) continue;
    if (!stopped_at && !b.moving) stopped_at = b.t;
    if (stopped_at && b.moving && !moving_again_at) moving_again_at = b.t;
  }
  ASSERT_TRUE(stopped_at) << "the base was told zero twist after the kill";
  // A safety bound, so real time: the deadman's 200 ms and a 5 ms base period (the lines
  // carry milliseconds).
  EXPECT_LE(*stopped_at - killed_at, 0.3);
  ASSERT_TRUE(moving_again_at) << "driven again after the restart";
  EXPECT_GT(*moving_again_at, restarted_at) << "nothing drove it while the server was down";
  EXPECT_GE(*moving_again_at, live_at - 0.001) << "nor before the regrown guidance was live";
  std::fprintf(stderr,
               "restart (%d nodes): down %.3f s; server start to live %.3f s; the base at zero "
               "twist %.3f s (from %.3f s after the kill); %d held commands\n",
               nodes, restarted_at - killed_at, live_at - restarted_at,
               *moving_again_at - *stopped_at, *stopped_at - killed_at, held);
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

// A server that stops answering (SIGSTOPped: the connection stays, nothing comes back; nginx
// holding a stream whose replica went looks the same). Breaking it looks like: the robot waits
// in its stream's Read for good, and a SIGTERM does not end it (the chaos run's robot, minutes).
TEST(RestartTest, ARobotWhoseServerStopsAnsweringAsksAgainAndStillStopsWhenTold) {
  ChildProcess server({kServer, "--listen", "127.0.0.1:0", "--metrics-listen", "off"});
  const std::string address = start_server(server);
  const ProcessResult made = run_process(kCtl + " --server " + address + " --json create-session");
  ASSERT_EQ(made.exit_code, 0) << made.err;
  const json created = json::parse(made.out);
  const std::string dir = temp_path("silent");
  std::filesystem::create_directories(dir);
  const std::string drive_log = dir + "/drive.jsonl";
  // Its stderr on the stdout the test reads.
  ChildProcess robot({"/bin/sh", "-c", "exec \"$0\" \"$@\" 2>&1", kRobot, "--server", address,
                      "--session", created["session_id"], "--token", created["token"],
                      "--drive-log", drive_log});
  bool driving = false;
  for (int i = 0; i < 200 && !driving; ++i) {
    driving = std::filesystem::exists(drive_log) && std::filesystem::file_size(drive_log) > 4096;
    if (!driving) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_TRUE(driving) << "the robot streams";
  server.signal(SIGSTOP);
  const double stopped_at = now_s();
  double ended_at = 0.0;
  for (std::string line; ended_at == 0.0 && !(line = robot.read_line(5000)).empty();) {
    if (line.find("stream ended (CANCELLED") != std::string::npos) ended_at = now_s();
  }
  ASSERT_GT(ended_at, 0.0) << "the robot gave up the silent stream";
  const double after = ended_at - stopped_at;
  std::fprintf(stderr, "silent server: stream ended %.3f s after the stop\n", after);
  EXPECT_GE(after, 1.9) << "not before its reply silence (2 s)";
  EXPECT_LT(after, 4.0);
  robot.signal(SIGTERM);  // Asking again meanwhile, of the same silent server.
  EXPECT_EQ(robot.wait(3000), 0) << "stopped when told, the server still silent";
  server.signal(SIGCONT);
  server.signal(SIGTERM);
  EXPECT_EQ(server.wait(10'000), 0);
}

}  // namespace
}  // namespace conav::testing
