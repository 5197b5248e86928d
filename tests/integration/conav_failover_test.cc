// Three conav-server replicas on one PostgreSQL, behind Debian's nginx with
// deploy/nginx/conav.conf: sessions driven through nginx, then the replica serving a live
// session SIGKILLed: the robot reconnects through nginx, another replica takes the session
// once its lease expired, and the robot reaches the goal.
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/integration/process.h"
#include "tests/support/dependency.h"
#include "tests/support/free_port.h"
#include "tests/support/postgres_server.h"

namespace conav::testing {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

const std::string kServer = CONAV_SERVER_PATH;
const std::string kCtl = CONAV_CTL_PATH;
const std::string kMock = CONAV_MOCK_PATH;
const std::string kRobot = CONAV_ROBOT_PATH;
const std::string kStation = CONAV_STATION_PATH;
const std::string kNginx = "/usr/sbin/nginx";

double now_s() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }

/// The deployed nginx file with loopback replicas and port, inside a main config that keeps
/// every file nginx writes in `dir`.
void write_nginx_config(const std::string& dir, const std::vector<std::string>& replicas,
                        int port) {
  std::string site = read_text(std::string(CONAV_SOURCE_DIR) + "/deploy/nginx/conav.conf");
  // The deployed servers' options (health checks) stay; only the addresses are the test's.
  std::smatch first;
  ASSERT_TRUE(std::regex_search(site, first, std::regex("\\n    server [^ ]+ ([^;]+);")));
  const std::string server_options = first[1];
  std::string servers;
  for (const std::string& r : replicas) {
    servers += "    server " + r + " " + server_options + ";\n";
  }
  site = std::regex_replace(site, std::regex("# replicas begin\\n(.|\\n)*# replicas end\\n"),
                            "# replicas begin\n" + servers + "    # replicas end\n");
  site = std::regex_replace(site, std::regex("listen 50050 http2;"),
                            "listen 127.0.0.1:" + std::to_string(port) + " http2;");
  ASSERT_NE(site.find("127.0.0.1:" + std::to_string(port)), std::string::npos);
  std::ofstream(dir + "/conav.conf") << site;
  std::ofstream(dir + "/nginx.conf") << "pid " << dir << "/nginx.pid;\n"
                                     << "error_log " << dir
                                     << "/error.log info;\n"
                                     // One process, the test's child: a worker of
                                     // its own would outlive a killed test (it has no
                                     // parent-death signal). The site file is the same.
                                     << "master_process off;\n"
                                     << "events { worker_connections 1024; }\n"
                                     << "http {\n"
                                     << "  access_log " << dir << "/access.log;\n"
                                     << "  client_body_temp_path " << dir << "/body;\n"
                                     << "  proxy_temp_path " << dir << "/proxy;\n"
                                     << "  fastcgi_temp_path " << dir << "/fastcgi;\n"
                                     << "  uwsgi_temp_path " << dir << "/uwsgi;\n"
                                     << "  scgi_temp_path " << dir << "/scgi;\n"
                                     << "  include " << dir << "/conav.conf;\n"
                                     << "}\n";
}

/// `conav-ctl get` through the proxy: the session and the replica that answered.
json get_session(const std::string& proxy, const std::string& id, const std::string& token) {
  const ProcessResult r =
      run_process(kCtl + " --server " + proxy + " --json get " + id + " --token " + token);
  if (r.exit_code != 0) return json::object();
  return json::parse(r.out);
}

/// A replica named `name` on the store, listening on `listen` (a port of 0: any).
std::unique_ptr<ChildProcess> start_replica(const std::string& dir, const std::string& store,
                                            const std::string& name, const std::string& listen,
                                            std::string* address) {
  const std::string config = dir + "/" + name + ".yaml";
  std::ofstream(config) << "store: " << store << "\nserver:\n  replica_name: " << name
                        << "\n  lease_s: 1.0\n";
  auto p = std::make_unique<ChildProcess>(std::vector<std::string>{
      kServer, "--config", config, "--listen", listen, "--metrics-listen", "off"});
  *address = start_server(*p);
  return p;
}

/// Waits (bounded) until conav-ctl answers through the proxy.
bool wait_healthy(const std::string& proxy) {
  const auto deadline = Clock::now() + std::chrono::seconds(10);
  while (Clock::now() < deadline) {
    if (run_process(kCtl + " --server " + proxy + " health").exit_code == 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

TEST(FailoverTest, AKilledReplicasSessionMovesToAnotherBehindNginxAndReachesTheGoal) {
  CONAV_REQUIRE(have_postgres_server(), "a PostgreSQL server (postgresql-15)");
  CONAV_REQUIRE(std::filesystem::exists(kNginx), "nginx (nginx-light)");
  PostgresServer pg;
  const std::string dir = temp_path("failover");
  std::filesystem::create_directories(dir);
  ::chmod(dir.c_str(), 0777);  // nginx's workers run unprivileged.

  std::map<std::string, std::unique_ptr<ChildProcess>> replicas;
  std::vector<std::string> addresses;
  for (const std::string name : {"r1", "r2", "r3"}) {
    addresses.emplace_back();
    replicas[name] = start_replica(dir, pg.url(), name, "127.0.0.1:0", &addresses.back());
  }
  const int port = free_loopback_port();
  write_nginx_config(dir, addresses, port);
  const ProcessResult checked =
      run_process(kNginx + " -t -p " + dir + " -c " + dir + "/nginx.conf");
  ASSERT_EQ(checked.exit_code, 0) << "nginx -t: " << checked.err;
  ChildProcess nginx({kNginx, "-p", dir, "-c", dir + "/nginx.conf", "-g", "daemon off;"});
  const std::string proxy = "127.0.0.1:" + std::to_string(port);
  ASSERT_TRUE(wait_healthy(proxy)) << read_text(dir + "/error.log");

  // How sessions spread: each is served by the replica its id hashes to.
  std::map<std::string, int> spread;
  for (int i = 0; i < 12; ++i) {
    const ProcessResult made = run_process(kCtl + " --server " + proxy + " --json create-session");
    ASSERT_EQ(made.exit_code, 0) << made.err;
    const json c = json::parse(made.out);
    const json got = get_session(proxy, c["session_id"], c["token"]);
    ++spread[got.value("replica", std::string("?"))];
  }
  std::string shown;
  for (const auto& [name, n] : spread) shown += " " + name + ":" + std::to_string(n);
  std::fprintf(stderr, "12 sessions over the replicas:%s\n", shown.c_str());
  EXPECT_GE(spread.size(), 2u) << "the ring spreads sessions";
  EXPECT_EQ(spread.count("?"), 0u) << "every reply names its replica";

  // conav-mock's sessions, pilot and robot streams through nginx.
  const ProcessResult mock = run_process(kMock + " --server " + proxy + " --sessions 3 --json");
  EXPECT_EQ(mock.exit_code, 0) << mock.err;
  const json mocked = json::parse(mock.out);
  EXPECT_EQ(mocked["reached_goal"], 3) << mock.out;
  EXPECT_EQ(mocked["failed"], 0) << mock.out;

  // A stream's body has no end: nginx's default client_max_body_size (1 MiB) would end any
  // stream past it with 413 (a pilot stream at 1 kHz after about half a minute). A 2,000 x
  // 2,000 grid is 4 MB of MapParts.
  {
    const std::string pgm = dir + "/big.pgm";
    std::ofstream img(pgm, std::ios::binary);
    img << "P5\n2000 2000\n255\n";
    std::string row(2000, static_cast<char>(254));
    for (int y = 0; y < 2000; ++y) {
      row[1000] = y % 400 < 300 ? 0 : static_cast<char>(254);  // A wall with doors.
      img << row;
    }
    img.close();
    std::ofstream(dir + "/big.yaml") << "image: big.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n";
    const ProcessResult big =
        run_process(kCtl + " --server " + proxy + " upload-map " + dir + "/big.yaml");
    EXPECT_EQ(big.exit_code, 0) << "4 MB through nginx: " << big.err;
  }

  // A robot and a station through nginx; kill the replica that serves them mid-drive.
  // 2,000 nodes in the suite; CONAV_FAILOVER_NODES=20000 for the figure the README reports.
  const char* nodes = std::getenv("CONAV_FAILOVER_NODES");
  // Made at r1 directly (any replica may create): the replica that takes the session over
  // has its tree already when it is r1, and regrows it otherwise; the line below says which.
  const ProcessResult made = run_process(
      kCtl + " --server " + addresses[0] +
      " --json create-session --turn-toward-safe-velocity --nodes " + (nodes ? nodes : "2000"));
  ASSERT_EQ(made.exit_code, 0) << made.err;
  const json created = json::parse(made.out);
  const std::string id = created["session_id"], token = created["token"];
  const std::string drive_log = dir + "/drive.jsonl";
  ChildProcess robot(
      {kRobot, "--server", proxy, "--session", id, "--token", token, "--drive-log", drive_log});
  ChildProcess station(
      {kStation, "--server", proxy, "--session", id, "--token", token, "--exit-at-goal"});
  json before;
  for (int i = 0; i < 600; ++i) {
    before = get_session(proxy, id, token);
    if (before.contains("robot_pose") && before["robot_pose"]["x_m"].get<double>() > 3.0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_GT(before["robot_pose"]["x_m"].get<double>(), 3.0) << before.dump();
  const std::string serving = before["replica"];
  const std::string holder = pg.psql("SELECT replica FROM leases WHERE session_id = '" + id + "'");
  EXPECT_EQ(holder.substr(0, holder.find('\n')), serving) << "the replica that answers leases it";
  ASSERT_TRUE(replicas.contains(serving)) << serving;

  const double killed_at = now_s();
  replicas[serving]->signal(SIGKILL);
  replicas[serving]->wait(5000);

  std::vector<std::string> lines;
  for (std::string line; !(line = station.read_line(90'000)).empty();) lines.push_back(line);
  EXPECT_EQ(station.wait(10'000), 0) << "the station saw the goal";
  const json after = get_session(proxy, id, token);
  EXPECT_EQ(after.value("state", std::string()), "SESSION_STATE_AT_GOAL") << after.dump();
  const std::string now_serving = after.value("replica", std::string());
  EXPECT_NE(now_serving, serving) << "x-conav-replica changed across the kill";
  EXPECT_TRUE(replicas.contains(now_serving)) << now_serving;
  robot.signal(SIGTERM);
  EXPECT_EQ(robot.wait(5000), 0);

  // The failover gap: zero twist at the robot from its last moving command before the kill to
  // its first after; and never a moving command from two replicas at once: the replicas that
  // sent moving commands (the drive log names each command's) come one after the other, each
  // in one run. Breaking it looks like: r1, r2, r1 (the killed replica's lease not waited
  // for, two replicas driving), or a gap past 2 s (the lease or the reconnect too slow).
  std::ifstream in(drive_log);
  double last_before = 0.0, first_after = 0.0;
  std::vector<std::string> drivers;  // Replicas of the moving commands, runs collapsed.
  for (std::string line; std::getline(in, line);) {
    const json d = json::parse(line);
    const bool moving = std::abs(d["speed_mps"].get<double>()) > 1e-9 ||
                        std::abs(d["yaw_rate_radps"].get<double>()) > 1e-9;
    if (!moving) continue;
    const std::string by = d.value("replica", std::string());
    EXPECT_FALSE(by.empty()) << "every drive command names its replica: " << line;
    if (drivers.empty() || drivers.back() != by) drivers.push_back(by);
    if (d["t_s"].get<double>() < killed_at) {
      last_before = d["t_s"];
    } else if (first_after == 0.0) {
      first_after = d["t_s"];
    }
  }
  ASSERT_GT(first_after, 0.0);
  const std::set<std::string> distinct(drivers.begin(), drivers.end());
  EXPECT_EQ(distinct.size(), drivers.size())
      << "a replica drove again after another had taken over: " << json(drivers).dump();
  EXPECT_EQ(drivers.front(), serving);
  EXPECT_EQ(drivers.back(), now_serving);
  const double gap = first_after - last_before;
  std::fprintf(stderr,
               "failover %s -> %s (%s nodes, made at r1): zero twist at the robot %.3f s (kill "
               "to moving %.3f s)\n",
               serving.c_str(), now_serving.c_str(), nodes ? nodes : "2000", gap,
               first_after - killed_at);
  if (!nodes) {
    EXPECT_LE(gap, 2.0) << "the README's 2 s at 2,000 nodes with a 1 s lease";
  }

  nginx.signal(SIGQUIT);
  EXPECT_EQ(nginx.wait(10'000), 0);
  for (auto& [name, p] : replicas) {
    if (name == serving) continue;
    p->signal(SIGTERM);
    EXPECT_EQ(p->wait(10'000), 0) << name;
  }
}

// nginx routed a session's station while the replica its ring names was down (to the next
// one, which took the lease) and its robot once that replica was back: one replica holds the
// lease for the station's stream, the other refuses the robot. Breaking it looks like: the
// robot refused for as long as the station's stream lasts, the goal never reached (what the
// chaos run found after restarting every replica at once).
TEST(FailoverTest, ASessionSplitAcrossTwoReplicasComesTogetherOnTheOneNginxNames) {
  CONAV_REQUIRE(have_postgres_server(), "a PostgreSQL server (postgresql-15)");
  CONAV_REQUIRE(std::filesystem::exists(kNginx), "nginx (nginx-light)");
  PostgresServer pg;
  const std::string dir = temp_path("split");
  std::filesystem::create_directories(dir);
  ::chmod(dir.c_str(), 0777);
  // Fixed ports: the replica restarted below must be where nginx knows it.
  std::map<std::string, std::string> listen;
  std::map<std::string, std::unique_ptr<ChildProcess>> replicas;
  std::vector<std::string> addresses;
  for (const std::string name : {"r1", "r2"}) {
    listen[name] = "127.0.0.1:" + std::to_string(free_loopback_port());
    addresses.emplace_back();
    replicas[name] = start_replica(dir, pg.url(), name, listen[name], &addresses.back());
  }
  const int port = free_loopback_port();
  write_nginx_config(dir, addresses, port);
  ChildProcess nginx({kNginx, "-p", dir, "-c", dir + "/nginx.conf", "-g", "daemon off;"});
  const std::string proxy = "127.0.0.1:" + std::to_string(port);
  ASSERT_TRUE(wait_healthy(proxy)) << read_text(dir + "/error.log");

  const ProcessResult made = run_process(kCtl + " --server " + proxy +
                                         " --json create-session --turn-toward-safe-velocity");
  ASSERT_EQ(made.exit_code, 0) << made.err;
  const json created = json::parse(made.out);
  const std::string id = created["session_id"], token = created["token"];
  const std::string named = get_session(proxy, id, token).value("replica", std::string());
  ASSERT_TRUE(replicas.contains(named)) << "the replica nginx's ring names: " << named;
  const std::string other = named == "r1" ? "r2" : "r1";
  const auto holder = [&] {
    const std::string h = pg.psql("SELECT replica FROM leases WHERE session_id = '" + id + "'");
    return h.substr(0, h.find('\n'));
  };

  // The station while the named replica is down: nginx marks it failed, the other one serves.
  replicas[named]->signal(SIGTERM);
  ASSERT_EQ(replicas[named]->wait(10'000), 0);
  ChildProcess station(
      {kStation, "--server", proxy, "--session", id, "--token", token, "--exit-at-goal"});
  for (int i = 0; i < 100 && holder() != other; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_EQ(holder(), other) << "the station's stream leased at the other replica";
  // The named replica back, and nginx sending the session there again (after fail_timeout).
  std::string again;
  replicas[named] = start_replica(dir, pg.url(), named, listen[named], &again);
  bool routed = false;
  for (int i = 0; i < 100 && !routed; ++i) {
    routed = get_session(proxy, id, token).value("replica", std::string()) == named;
    if (!routed) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_TRUE(routed) << "nginx routes the session to " << named << " again";
  ASSERT_EQ(holder(), other) << "still split when the robot comes";

  const std::string drive_log = dir + "/drive.jsonl";
  ChildProcess robot(
      {kRobot, "--server", proxy, "--session", id, "--token", token, "--drive-log", drive_log});
  std::vector<std::string> lines;
  for (std::string line; !(line = station.read_line(60'000)).empty();) lines.push_back(line);
  EXPECT_EQ(station.wait(10'000), 0) << "the station saw the goal";
  EXPECT_EQ(get_session(proxy, id, token).value("state", std::string()), "SESSION_STATE_AT_GOAL");
  robot.signal(SIGTERM);
  EXPECT_EQ(robot.wait(5000), 0);
  std::ifstream in(drive_log);
  std::set<std::string> drivers;
  int moving = 0;
  for (std::string line; std::getline(in, line);) {
    if (!json::accept(line)) continue;  // The last, cut by a kill.
    const json d = json::parse(line);
    if (std::abs(d["speed_mps"].get<double>()) < 1e-9) continue;
    ++moving;
    drivers.insert(d.value("replica", std::string()));
  }
  EXPECT_GT(moving, 0);
  EXPECT_EQ(drivers, std::set<std::string>{named}) << "driven where nginx sends the session";

  nginx.signal(SIGQUIT);
  EXPECT_EQ(nginx.wait(10'000), 0);
  for (auto& [name, p] : replicas) {
    p->signal(SIGTERM);
    EXPECT_EQ(p->wait(10'000), 0) << name;
  }
}

}  // namespace
}  // namespace conav::testing
