// The server's memory after a flood of sessions closes: the tree cache drops what closed
// sessions let go of down to tree_cache_mb, and the allocator gives the pages back (before,
// 200 sessions of 2,000-node trees left 608 MB resident after they all closed).
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "tests/integration/process.h"

namespace conav::testing {
namespace {

const std::string kServer = CONAV_SERVER_PATH;
const std::string kCtl = CONAV_CTL_PATH;

double rss_mb(int pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return -1.0;
}

TEST(ServerMemoryTest, AFloodOfSessionsThatClosesLeavesNoMoreThanTheTreeBudget) {
  const std::string dir = temp_path("memory");
  std::filesystem::create_directories(dir);
  constexpr int kSessions = 40;
  constexpr double kBudgetMb = 8.0;
  std::ofstream(dir + "/server.yaml")
      << "server:\n  tree_cache_mb: 8\n  max_sessions_per_key: 100\n  max_sessions: 100\n";
  ChildProcess server({kServer, "--config", dir + "/server.yaml", "--listen", "127.0.0.1:0",
                       "--metrics-listen", "off", "--store", "memory"});
  const std::string address = start_server(server);
  const double start_mb = rss_mb(server.pid());

  // Each session on a tree of its own (its seed), kept by its session while it is open.
  const std::string ctl = kCtl + " --server " + address;
  std::ofstream(dir + "/flood.sh")
      << "set -e\nfor i in $(seq " << kSessions << "); do\n  " << ctl
      << " create-session --nodes 2000 --seed $i | awk '/^(session|token)/ {printf \"%s \", "
         "$2} END {print \"\"}' >> "
      << dir << "/sessions\ndone\nfor _ in $(seq 600); do " << ctl
      << " list | grep -q planning || exit 0; sleep 0.1; done\nexit 1\n";
  const ProcessResult flood = run_process("bash " + dir + "/flood.sh");
  ASSERT_EQ(flood.exit_code, 0) << flood.out << flood.err;
  const double peak_mb = rss_mb(server.pid());
  // The flood is big enough to say something: its trees are well past the budget.
  ASSERT_GT(peak_mb - start_mb, 6 * kBudgetMb) << "start " << start_mb << " MB";

  std::ofstream(dir + "/close.sh")
      << "set -e\nwhile read -r id token; do " << ctl
      << " close \"$id\" --token \"$token\" > /dev/null; done < " << dir << "/sessions\n";
  const ProcessResult close = run_process("bash " + dir + "/close.sh");
  ASSERT_EQ(close.exit_code, 0) << close.out << close.err;

  // Housekeeping runs once a second: wait for it (up to 20 s), then the bound: the budget
  // and what the server needs to run (measured: 300 MB with 256 MB after 200 sessions).
  const double bound_mb = start_mb + kBudgetMb + 16.0;
  double after_mb = rss_mb(server.pid());
  for (int i = 0; i < 200 && after_mb > bound_mb; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    after_mb = rss_mb(server.pid());
  }
  EXPECT_LE(after_mb, bound_mb) << "start " << start_mb << " MB, peak " << peak_mb << " MB";
  std::printf("RSS %.1f MB at start, %.1f MB with %d sessions, %.1f MB after they closed\n",
              start_mb, peak_mb, kSessions, after_mb);

  server.signal(SIGTERM);
  EXPECT_EQ(server.wait(10000), 0);
}

}  // namespace
}  // namespace conav::testing
