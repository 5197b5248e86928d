#include "tests/integration/process.h"

#include <filesystem>

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <gtest/gtest.h>

namespace conav::testing {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

namespace {

/// The test process's own temporary folder: every temp_path() and test_store() is inside it,
/// and it goes, with everything in it, when the process exits.
class TempRoot {
 public:
  TempRoot() : path_(::testing::TempDir() + "conav_" + std::to_string(::getpid())) {
    remove_stale();
    std::filesystem::create_directories(path_);
  }
  ~TempRoot() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  const std::string& path() const { return path_; }

 private:
  /// The folders of test processes that were killed (no exit ran their destructor): those
  /// whose process is gone.
  static void remove_stale() {
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(::testing::TempDir(), ec)) {
      const std::string name = e.path().filename().string();
      if (name.rfind("conav_", 0) != 0) continue;
      char* end = nullptr;
      const long pid = std::strtol(name.c_str() + 6, &end, 10);
      if (end == name.c_str() + 6 || *end != '\0' || pid <= 0) continue;
      if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
        std::filesystem::remove_all(e.path(), ec);
      }
    }
  }

  std::string path_;
};

const std::string& temp_root() {
  static const TempRoot root;
  return root.path();
}

/// In a forked child, before exec: a process group of its own (a timeout or the destructor
/// kills the whole group) and death with the test process (PR_SET_PDEATHSIG), so nothing a
/// test starts outlives it, however it ends. Only async-signal-safe calls.
void become_a_child_of(pid_t parent) {
  ::setpgid(0, 0);
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(125);  // The parent went before the prctl.
}

}  // namespace

std::string temp_path(const std::string& name) {
  static std::atomic<int> counter{0};
  return temp_root() + "/" + std::to_string(counter++) + "_" + name;
}

std::string test_store() {
  const std::string dir = temp_path("store");
  std::filesystem::create_directories(dir);
  return "sqlite://" + dir + "/sessions.db";
}

ProcessResult run_process(const std::string& command, std::chrono::seconds timeout) {
  const std::string out = temp_path("stdout");
  const std::string err = temp_path("stderr");
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    become_a_child_of(parent);
    const int in_fd = ::open("/dev/null", O_RDONLY);
    const int out_fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err_fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in_fd < 0 || out_fd < 0 || err_fd < 0 || ::dup2(in_fd, 0) < 0 || ::dup2(out_fd, 1) < 0 ||
        ::dup2(err_fd, 2) < 0) {
      ::_exit(126);
    }
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  int status = 0;
  bool timed_out = false;
  while (::waitpid(pid, &status, WNOHANG) != pid) {
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(-pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ProcessResult r;
  r.exit_code = !timed_out && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  if (timed_out) {
    r.err += "\n[run_process: '" + command + "' killed after " + std::to_string(timeout.count()) +
             " s]\n";
  }
  std::remove(out.c_str());
  std::remove(err.c_str());
  return r;
}

}  // namespace conav::testing

#include <fcntl.h>
#include <poll.h>
#include <signal.h>

#include <chrono>
#include <stdexcept>
#include <thread>

namespace conav::testing {

ChildProcess::ChildProcess(const std::vector<std::string>& argv) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("pipe failed");
  const pid_t parent = ::getpid();
  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    become_a_child_of(parent);
    ::dup2(fds[1], 1);
    ::close(fds[0]);
    ::close(fds[1]);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  out_fd_ = fds[0];
}

ChildProcess::~ChildProcess() {
  if (!exited_) {
    if (pid_ > 0) ::kill(-pid_, SIGKILL);  // It and whatever it started.
    wait(5000);
  }
  if (out_fd_ >= 0) ::close(out_fd_);
}

std::string ChildProcess::read_line(int timeout_ms) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  for (;;) {
    const auto nl = buffer_.find('\n');
    if (nl != std::string::npos) {
      std::string line = buffer_.substr(0, nl);
      buffer_.erase(0, nl + 1);
      return line;
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return "";
    pollfd p{out_fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) return "";
    char chunk[512];
    const ssize_t n = ::read(out_fd_, chunk, sizeof(chunk));
    if (n <= 0) return "";
    buffer_.append(chunk, static_cast<std::size_t>(n));
  }
}

void ChildProcess::signal(int sig) {
  if (pid_ > 0 && !exited_) ::kill(pid_, sig);
}

int ChildProcess::wait(int timeout_ms) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  for (;;) {
    int status = 0;
    const pid_t r = ::waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      exited_ = true;
      return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &status, 0);
      exited_ = true;
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

std::string start_server(ChildProcess& server) {
  const std::string line = server.read_line();
  const std::string prefix = "conav-server: listening on ";
  if (line.rfind(prefix, 0) != 0) throw std::runtime_error("conav-server said: '" + line + "'");
  return line.substr(prefix.size());
}

}  // namespace conav::testing

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <algorithm>

namespace conav::testing {

TcpProxy::TcpProxy(const std::string& target) {
  target_port_ = std::stoi(target.substr(target.rfind(':') + 1));
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
  int one = 1;
  ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  ::inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
  if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0 ||
      ::listen(listen_fd_, 16) != 0) {
    throw std::runtime_error("proxy: cannot listen");
  }
  socklen_t len = sizeof(a);
  ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&a), &len);
  port_ = ntohs(a.sin_port);
  acceptor_ = std::thread([this] { accept_loop(); });
}

TcpProxy::~TcpProxy() {
  stop_ = true;
  ::shutdown(listen_fd_, SHUT_RDWR);
  ::close(listen_fd_);
  cut(std::chrono::milliseconds(0));
  acceptor_.join();
  for (std::thread& t : threads_) t.join();
}

std::string TcpProxy::address() const { return "127.0.0.1:" + std::to_string(port_); }

void TcpProxy::cut(std::chrono::milliseconds down) {
  const std::lock_guard lock(mutex_);
  down_until_ = std::chrono::steady_clock::now() + down;
  for (int fd : open_) ::shutdown(fd, SHUT_RDWR);
  open_.clear();
}

void TcpProxy::accept_loop() {
  while (!stop_) {
    const int client = ::accept(listen_fd_, nullptr, nullptr);
    if (client < 0) return;
    {
      const std::lock_guard lock(mutex_);
      if (std::chrono::steady_clock::now() < down_until_) {  // The link is down: refuse.
        ::close(client);
        continue;
      }
    }
    const int server = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(target_port_));
    ::inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
    if (::connect(server, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0) {
      ::close(client);
      ::close(server);
      continue;
    }
    const std::lock_guard lock(mutex_);
    open_.push_back(client);
    open_.push_back(server);
    threads_.emplace_back([this, client, server] { pipe(client, server); });
  }
}

void TcpProxy::pipe(int a, int b) {
  char buf[16384];
  pollfd fds[2] = {{a, POLLIN, 0}, {b, POLLIN, 0}};
  while (!stop_) {
    if (::poll(fds, 2, 100) < 0) break;
    bool closed = false;
    for (int i = 0; i < 2 && !closed; ++i) {
      if (fds[i].revents & (POLLIN | POLLHUP | POLLERR)) {
        const ssize_t n = ::read(fds[i].fd, buf, sizeof(buf));
        if (n <= 0 || ::write(fds[1 - i].fd, buf, static_cast<std::size_t>(n)) != n) closed = true;
      }
    }
    if (closed) break;
  }
  ::close(a);
  ::close(b);
}

}  // namespace conav::testing
