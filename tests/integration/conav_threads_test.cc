// The server's threads as the kernel runs them (docs/threading.md): the streams' at the normal
// priority, the planner's at SCHED_IDLE, the recorder's, store writer's and page's at
// SCHED_BATCH; and a plan asked for under 16 pilot streams at 1 kHz still finishes.
#include <sched.h>

#include <chrono>
#include <csignal>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/integration/process.h"
#include "tests/support/free_port.h"

namespace conav::testing {
namespace {

using nlohmann::json;

const std::string kServer = CONAV_SERVER_PATH;
const std::string kLoad = CONAV_LOAD_PATH;

struct ThreadLook {
  int policy = -1;
  int nice = 0;
};

/// Every thread of `pid` by name (several of one name: the last read).
std::multimap<std::string, ThreadLook> threads_of(int pid) {
  std::multimap<std::string, ThreadLook> out;
  const std::filesystem::path tasks = "/proc/" + std::to_string(pid) + "/task";
  for (const auto& task : std::filesystem::directory_iterator(tasks)) {
    std::string name;
    std::getline(std::ifstream(task.path() / "comm"), name);
    std::string stat;
    std::getline(std::ifstream(task.path() / "stat"), stat);
    // After "pid (comm) ": field 3 is the state; nice is field 19, policy field 41.
    std::istringstream rest(stat.substr(stat.rfind(')') + 2));
    std::vector<std::string> f{"", "", ""};
    for (std::string word; rest >> word;) f.push_back(word);
    if (f.size() <= 41) continue;  // Gone while being read.
    out.emplace(name, ThreadLook{std::stoi(f[41]), std::stoi(f[19])});
  }
  return out;
}

TEST(ServerThreadsTest, WhatIsNotAStreamYieldsToThemAndAPlanUnderLoadStillFinishes) {
  const std::string dir = temp_path("threads");
  std::filesystem::create_directories(dir + "/recordings");
  const std::string config = dir + "/server.yaml";
  // The defaults for the priorities (deploy/server.yaml): nothing about them is set here.
  std::ofstream(config) << "http_listen: 127.0.0.1:0\nrecording:\n  dir: " << dir
                        << "/recordings\n  all_sessions: true\nstore: sqlite://" << dir
                        << "/s.db\nserver:\n  max_tree_nodes: 20000\n";
  ChildProcess server({kServer, "--config", config, "--listen", "127.0.0.1:0", "--metrics-listen",
                       "127.0.0.1:" + std::to_string(free_loopback_port())});
  const std::string address = start_server(server);

  // Each thread names and lowers itself when it starts, and the page's starts after the
  // "listening on" line: wait (on the names, up to 10 s) for all of them to be there.
  const std::set<std::string> background = {"conav-store", "conav-recorder", "conav-http",
                                            "conav-metrics"};
  auto threads = threads_of(server.pid());
  for (int i = 0; i < 200; ++i) {
    bool all = threads.count("conav-planner") > 0;
    for (const std::string& name : background) all = all && threads.count(name) > 0;
    if (all) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    threads = threads_of(server.pid());
  }
  const auto look = [&](const std::string& name) {
    const auto it = threads.find(name);
    EXPECT_NE(it, threads.end()) << "no thread named " << name;
    return it == threads.end() ? ThreadLook{} : it->second;
  };
  EXPECT_EQ(look("conav-planner").policy, SCHED_IDLE);
  for (const std::string& name : background) {
    EXPECT_EQ(look(name).policy, SCHED_BATCH) << name;
    EXPECT_EQ(look(name).nice, 10) << name;
  }
  // Everything else, gRPC's threads among them, runs as the streams do.
  std::size_t normal = 0;
  for (const auto& [name, t] : threads) {
    if (name == "conav-planner" || background.count(name) > 0) continue;
    EXPECT_EQ(t.policy, SCHED_OTHER) << name;
    EXPECT_EQ(t.nice, 0) << name;
    ++normal;
  }
  EXPECT_GE(normal, 3u);

  // 16 streams at 1 kHz, each answered, while a 5,000-node tree is planned on the idle
  // thread: it finishes its nodes well within the planner's own 30 s budget (measured
  // 1-2 s on a 2-core machine; docs/threading.md).
  const ProcessResult r = run_process(
      kLoad + " --server " + address +
      " --no-echo --sessions 16 --rate-hz 1000 --duration-s 3 --plan-nodes 5000 --json");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["total_received"], j["total_sent"]);
  EXPECT_EQ(j["total_sent"], 16 * 3000);
  EXPECT_LT(j["plan_wait_s"].get<double>(), 25.0);

  server.signal(SIGTERM);
  EXPECT_EQ(server.wait(10000), 0);
}

}  // namespace
}  // namespace conav::testing
