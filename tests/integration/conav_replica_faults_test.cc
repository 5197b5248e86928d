// A replica on PostgreSQL meets a fault while it drives a session, once each, with the
// chaos run's invariants (issue 25) checked on the robot's drive log:
//  - its link to the database is cut for 3 s (conav-relay between them holds every byte, as
//    a partition would without TCP giving up): the lease's renewal hangs, and the robot must
//    be at zero twist by the lease's end (the next replica may take the session from then
//    on), move again soon after the link is back, and reach the goal;
//  - it is stopped for 3 s (SIGSTOP, as a stalled VM or a long pause): when it wakes it must
//    not drive on what it held before: no moving command carries a pilot command older than
//    the pilot timeout (plus the link's own time).
#include <signal.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/integration/process.h"
#include "tests/support/dependency.h"
#include "tests/support/postgres_server.h"

namespace conav::testing {
namespace {

using nlohmann::json;

const std::string kServer = CONAV_SERVER_PATH;
const std::string kCtl = CONAV_CTL_PATH;
const std::string kRobot = CONAV_ROBOT_PATH;
const std::string kStation = CONAV_STATION_PATH;
const std::string kRelay = CONAV_RELAY_PATH;

constexpr double kLeaseS = 1.0;

double steady_now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// r1 on `store` (lease kLeaseS, pilot timeout 0.2 s), a session on it, and conav-robot
/// (its drive log in `dir`) and conav-station driving it.
struct Drive {
  void start(const std::string& store, const std::string& dir) {
    const std::string config = dir + "/server.yaml";
    std::ofstream(config) << "store: " << store
                          << "\nserver:\n  replica_name: r1\n  lease_s: " << kLeaseS
                          << "\n  pilot_timeout_s: 0.2\n";
    server = std::make_unique<ChildProcess>(std::vector<std::string>{
        kServer, "--config", config, "--listen", "127.0.0.1:0", "--metrics-listen", "off"});
    address = start_server(*server);
    const ProcessResult made = run_process(kCtl + " --server " + address +
                                           " --json create-session --turn-toward-safe-velocity");
    ASSERT_EQ(made.exit_code, 0) << made.err;
    const json created = json::parse(made.out);
    id = created["session_id"];
    token = created["token"];
    log = dir + "/drive.jsonl";
    robot = std::make_unique<ChildProcess>(std::vector<std::string>{
        kRobot, "--server", address, "--session", id, "--token", token, "--drive-log", log});
    station = std::make_unique<ChildProcess>(std::vector<std::string>{
        kStation, "--server", address, "--session", id, "--token", token, "--exit-at-goal"});
  }
  /// Until the station has seen the goal; then the robot stops.
  void finish() {
    for (std::string line; !(line = station->read_line(120'000)).empty();) {
    }
    EXPECT_EQ(station->wait(10'000), 0) << "the station saw the goal";
    robot->signal(SIGTERM);
    EXPECT_EQ(robot->wait(5000), 0);
  }
  std::unique_ptr<ChildProcess> server, robot, station;
  std::string address, id, token, log;
};

/// A drive command as the robot logged it.
struct Logged {
  double t_s = 0.0, pilot_stamp_s = 0.0;
  bool moving = false, held = false;
};

std::vector<Logged> read_drive_log(const std::string& path) {
  std::vector<Logged> out;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    const json d = json::parse(line);
    out.push_back({d["t_s"], d["pilot_stamp_s"],
                   std::abs(d["speed_mps"].get<double>()) > 1e-9 ||
                       std::abs(d["yaw_rate_radps"].get<double>()) > 1e-9,
                   d.value("held", false)});
  }
  return out;
}

/// `conav-ctl get`'s robot x, or -1 when the call fails.
double robot_x(const std::string& server, const std::string& id, const std::string& token) {
  const ProcessResult r =
      run_process(kCtl + " --server " + server + " --json get " + id + " --token " + token);
  if (r.exit_code != 0) return -1.0;
  const json j = json::parse(r.out);
  return j.contains("robot_pose") ? j["robot_pose"].value("x_m", -1.0) : -1.0;
}

// Breaking it looks like: a replica that wakes from a stop and drives the robot on the
// pilot's command from before it (the last one it held, or those queued in its sockets), or
// never drives again.
TEST(ReplicaFaultTest, AReplicaStoppedFor3sDrivesNothingOldWhenItWakes) {
  CONAV_REQUIRE(have_postgres_server(), "a PostgreSQL server (postgresql-15)");
  PostgresServer pg;
  const std::string dir = temp_path("replica-stop");
  std::filesystem::create_directories(dir);
  Drive drive;
  ASSERT_NO_FATAL_FAILURE(drive.start(pg.url(), dir));
  bool driving = false;
  for (int i = 0; i < 600 && !driving; ++i) {
    driving = robot_x(drive.address, drive.id, drive.token) > 2.5;
    if (!driving) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_TRUE(driving) << "the robot never got going";
  const double stopped_at = steady_now_s();
  drive.server->signal(SIGSTOP);
  std::this_thread::sleep_for(std::chrono::seconds(3));
  const double woken_at = steady_now_s();
  drive.server->signal(SIGCONT);
  drive.finish();

  int old_moving = 0, moving_after = 0;
  double first_moving_after = 0.0, oldest_s = 0.0;
  for (const Logged& d : read_drive_log(drive.log)) {
    if (!d.moving || d.t_s < stopped_at) continue;
    ++moving_after;
    if (first_moving_after == 0.0) first_moving_after = d.t_s;
    // The pilot's clock is this machine's steady clock too (the station stamps with it).
    const double age = d.t_s - d.pilot_stamp_s;
    oldest_s = std::max(oldest_s, age);
    if (age > 0.2 + 0.3) ++old_moving;  // The timeout, and the link's and the CPU's time.
  }
  ASSERT_GT(moving_after, 0) << "never moved after the stop";
  EXPECT_EQ(old_moving, 0) << "moving commands carrying a pilot command from before the stop";
  EXPECT_LT(first_moving_after - woken_at, 2.0) << "moved again within 2 s of waking";
  std::fprintf(stderr,
               "replica stopped 3 s: moving again %.3f s after it woke; the oldest pilot command "
               "driven after it %.3f s old\n",
               first_moving_after - woken_at, oldest_s);
  drive.server->signal(SIGTERM);
  EXPECT_EQ(drive.server->wait(10'000), 0);
}

// Breaking it looks like: the robot driven on through the whole cut (nothing on the drive
// path knew the lease had run out while its renewal hung), or never again after it.
TEST(ReplicaFaultTest, ACutLinkToTheStoreStopsTheRobotAtTheLeasesEndAndItDrivesOnAfter) {
  CONAV_REQUIRE(have_postgres_server(), "a PostgreSQL server (postgresql-15)");
  PostgresServer pg;
  const std::string dir = temp_path("store-link");
  std::filesystem::create_directories(dir);

  // The cut comes 12 s after the relay starts: the server's start, the plan and the first
  // metres of the drive come before it (the test checks it was driving).
  ChildProcess relay({kRelay, "--listen", "127.0.0.1:0", "--target",
                      "127.0.0.1:" + std::to_string(pg.port()), "--cut-at-s", "12", "--cut-for-s",
                      "3"});
  std::string relay_address;
  double cut_begin = 0.0, cut_end = 0.0;
  for (int i = 0; i < 4 && cut_end == 0.0; ++i) {
    const std::string line = relay.read_line();
    if (const auto at = line.find("listening on "); at != std::string::npos) {
      relay_address = line.substr(at + 13);
    }
    std::sscanf(line.c_str(), "conav-relay: cut from steady %lf s to %lf s", &cut_begin, &cut_end);
  }
  ASSERT_FALSE(relay_address.empty());
  ASSERT_GT(cut_end, cut_begin) << "the relay said when it cuts";

  Drive drive;
  ASSERT_NO_FATAL_FAILURE(drive.start("postgresql://conav@" + relay_address + "/conav", dir));
  drive.finish();

  // The drive log, against the relay's cut (both on this machine's steady clock).
  double last_moving_before = 0.0, stopped_at = 0.0, first_moving_after = 0.0;
  int moving_while_lapsed = 0, held_in_cut = 0, commands_in_cut = 0;
  for (const Logged& d : read_drive_log(drive.log)) {
    const double t = d.t_s;
    // The lease was renewed last at or before the cut began: it has run out by
    // cut_begin + lease_s; 300 ms for the command already on its way and the robot's clock.
    if (t > cut_begin + kLeaseS + 0.3 && t < cut_end) {
      ++commands_in_cut;
      if (d.moving) ++moving_while_lapsed;
      if (d.held) ++held_in_cut;
    }
    if (!d.moving) continue;
    if (t < cut_begin) last_moving_before = t;
    if (t < cut_end) stopped_at = t;
    if (t >= cut_end && first_moving_after == 0.0) first_moving_after = t;
  }
  ASSERT_GT(last_moving_before, cut_begin - 2.0) << "the robot was driving when the link went";
  ASSERT_GT(commands_in_cut, 0) << "the robot stream went on through the cut";
  EXPECT_EQ(moving_while_lapsed, 0) << "moving commands past the lease's end, during the cut";
  EXPECT_EQ(held_in_cut, commands_in_cut) << "each said held (the lease), not stale";
  ASSERT_GT(first_moving_after, 0.0) << "never moved again";
  EXPECT_LT(first_moving_after - cut_end, 2.0) << "moved again within 2 s of the link's return";
  std::fprintf(stderr,
               "store link cut %.3f s: last moving command %.3f s after it began, first after "
               "its end %.3f s later (%d commands held meanwhile)\n",
               cut_end - cut_begin, stopped_at - cut_begin, first_moving_after - cut_end,
               held_in_cut);
  drive.server->signal(SIGTERM);
  EXPECT_EQ(drive.server->wait(10'000), 0);
  relay.signal(SIGTERM);
  EXPECT_EQ(relay.wait(5000), 0);
}

}  // namespace
}  // namespace conav::testing
