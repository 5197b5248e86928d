#pragma once

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace conav::testing {

/// What a finished process left behind.
struct ProcessResult {
  int exit_code = -1;  ///< -1 when it did not exit normally (a signal, a crash).
  std::string out;
  std::string err;
};

/// Runs `command` through /bin/sh and waits for it, capturing stdout and stderr; after
/// `timeout` its whole process group is killed (exit_code -1, and a line saying so in err).
/// It dies with the test process too (PR_SET_PDEATHSIG).
ProcessResult run_process(const std::string& command,
                          std::chrono::seconds timeout = std::chrono::seconds(120));

/// A fresh file path in the test process's temporary folder, which is removed (with all in
/// it) when the process exits.
std::string temp_path(const std::string& name);

/// A session store of the test's own for a conav-server (`--store`): a SQLite file in a new
/// folder under the test's temporary directory, so no two servers of the suite share one.
std::string test_store();

/// Reads a whole file ("" when missing).
std::string read_text(const std::string& path);

}  // namespace conav::testing

namespace conav::testing {

/// A process running beside the test (a server): started with its stdout on a pipe, ended
/// with a signal. In a process group of its own, and killed with the test process
/// (PR_SET_PDEATHSIG) however that ends; the destructor kills its group if it still runs.
class ChildProcess {
 public:
  /// Starts `argv[0]` with `argv`.
  /// @throws std::runtime_error when it cannot be started.
  explicit ChildProcess(const std::vector<std::string>& argv);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// The next line of its stdout, waiting up to `timeout_ms`; "" on timeout or end.
  std::string read_line(int timeout_ms = 10000);
  void signal(int sig);
  int pid() const { return pid_; }
  /// Waits up to `timeout_ms` for it to exit; its exit code, or -1 (killed, or still running:
  /// then it is killed).
  int wait(int timeout_ms = 10000);

 private:
  int pid_ = -1;
  int out_fd_ = -1;
  std::string buffer_;
  bool exited_ = false;
};

/// Starts conav-server on a free loopback port and returns "127.0.0.1:PORT".
std::string start_server(ChildProcess& server);

}  // namespace conav::testing

namespace conav::testing {

/// A TCP proxy on loopback that can cut every connection through it at once: a network
/// failure between a client and a server that both stay up.
class TcpProxy {
 public:
  /// Listens on 127.0.0.1:0 and forwards to `target` ("127.0.0.1:PORT").
  explicit TcpProxy(const std::string& target);
  ~TcpProxy();
  std::string address() const;
  /// Closes every connection open now, and refuses new ones for `down` (a link that stays
  /// down that long); then accepts them again.
  void cut(std::chrono::milliseconds down = std::chrono::milliseconds(0));

 private:
  void accept_loop();
  void pipe(int a, int b);

  int listen_fd_ = -1;
  int target_port_ = 0;
  int port_ = 0;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::chrono::steady_clock::time_point down_until_{};
  std::vector<int> open_;
  std::vector<std::thread> threads_;
  std::thread acceptor_;
};

}  // namespace conav::testing
