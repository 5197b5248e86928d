#include "tests/support/postgres_server.h"

#include "tests/support/free_port.h"

#include <fcntl.h>
#include <grp.h>
#include <netinet/in.h>
#include <pwd.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <thread>
#include <vector>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace conav::testing {
namespace {

/// The newest PostgreSQL server on the machine: Debian installs each major version under
/// /usr/lib/postgresql/N/bin ("" when there is none).
std::string server_bin() {
  namespace fs = std::filesystem;
  int newest = -1;
  std::string bin;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/usr/lib/postgresql", ec)) {
    const std::string name = e.path().filename().string();
    char* end = nullptr;
    const long version = std::strtol(name.c_str(), &end, 10);
    if (end == name.c_str() || *end != '\0') continue;
    if (version > newest && fs::exists(e.path() / "bin" / "pg_ctl")) {
      newest = static_cast<int>(version);
      bin = (e.path() / "bin").string() + "/";
    }
  }
  return bin;
}

const std::string kBin = server_bin();

/// Runs a shell command; its stdout and stderr. @throws std::runtime_error on failure.
std::string run(const std::string& command) {
  std::string out;
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  if (!p) throw std::runtime_error("cannot run: " + command);
  char buf[4096];
  while (const std::size_t n = std::fread(buf, 1, sizeof(buf), p)) out.append(buf, n);
  const int status = ::pclose(p);
  if (status != 0) throw std::runtime_error(command + " failed:\n" + out);
  return out;
}

/// The data folders of test processes that were killed (their destructor never ran): those
/// whose process is gone. Their postmasters died with them (PR_SET_PDEATHSIG).
void remove_stale_data() {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/tmp", ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("conav-pg-", 0) != 0) continue;
    char* end = nullptr;
    const long pid = std::strtol(name.c_str() + 9, &end, 10);
    if (end == name.c_str() + 9 || *end != '-' || pid <= 0) continue;
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) fs::remove_all(e.path(), ec);
  }
}

}  // namespace

bool have_postgres_server() { return !kBin.empty(); }

std::string PostgresServer::as_owner(const std::string& command) const {
  // Single quotes inside are the caller's to avoid: the command goes through one more shell.
  return ::geteuid() == 0 ? "runuser -u postgres -- sh -c '" + command + "'" : command;
}

PostgresServer::PostgresServer() {
  if (kBin.empty()) throw std::runtime_error("no PostgreSQL server under /usr/lib/postgresql");
  remove_stale_data();
  std::string tmpl = "/tmp/conav-pg-" + std::to_string(::getpid()) + "-XXXXXX";
  if (!::mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
  dir_ = tmpl;
  if (::geteuid() == 0) run("chown postgres: " + dir_);
  run(as_owner(kBin + "initdb -D " + dir_ + "/data -A trust -U conav -E UTF8 --no-sync"));
  port_ = free_loopback_port();
  start();
  run(kBin + "createdb -h 127.0.0.1 -p " + std::to_string(port_) + " -U conav conav");
}

PostgresServer::~PostgresServer() {
  try {
    stop();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "PostgresServer: %s\n", e.what());
  }
  std::error_code ignored;
  std::filesystem::remove_all(dir_, ignored);
}

void PostgresServer::start() {
  // The postmaster is this process's own child (no pg_ctl, which would leave it to init),
  // with PR_SET_PDEATHSIG: a test that is killed takes its database down with it.
  const std::string data = dir_ + "/data", port = std::to_string(port_);
  const std::string log = dir_ + "/log";
  std::vector<std::string> argv{kBin + "postgres", "-D", data, "-p", port, "-k", dir_, "-c",
                                "listen_addresses=127.0.0.1",
                                // A test's database need not survive a power cut.
                                "-c", "fsync=off"};
  std::vector<char*> args;
  for (std::string& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  const passwd* owner = ::geteuid() == 0 ? ::getpwnam("postgres") : nullptr;
  if (::geteuid() == 0 && owner == nullptr) throw std::runtime_error("no user postgres");
  const pid_t parent = ::getpid();
  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    if (owner != nullptr && (::setgroups(0, nullptr) != 0 || ::setgid(owner->pw_gid) != 0 ||
                             ::setuid(owner->pw_uid) != 0)) {
      ::_exit(126);
    }
    // After the credentials change, which clears it.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(125);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0600);
    if (fd < 0 || ::dup2(fd, 1) < 0 || ::dup2(fd, 2) < 0) ::_exit(124);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  running_ = true;
  // Ready when pg_isready says it accepts connections (up in about 3 s; 30 at most).
  for (int i = 0; i < 300; ++i) {
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      running_ = false;
      throw std::runtime_error("postgres exited at start:\n" + run("cat " + log + " || true"));
    }
    if (std::system((kBin + "pg_isready -q -h 127.0.0.1 -p " + port + " -t 1").c_str()) == 0) {
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  stop();
  throw std::runtime_error("postgres did not accept connections within 30 s");
}

void PostgresServer::stop() {
  if (!running_) return;
  running_ = false;
  // SIGQUIT: the immediate shutdown, as a crash would leave it; SIGKILL if it lingers.
  ::kill(pid_, SIGQUIT);
  for (int i = 0; i < 100; ++i) {
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ::kill(pid_, SIGKILL);
  int status = 0;
  ::waitpid(pid_, &status, 0);
}

std::string PostgresServer::url() const {
  return "postgresql://conav@127.0.0.1:" + std::to_string(port_) + "/conav";
}

std::string PostgresServer::psql(const std::string& sql) const {
  // Through a file: SQL may hold quotes and dollar signs no shell should see.
  const std::string file = dir_ + "/query.sql";
  FILE* f = std::fopen(file.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + file);
  std::fputs(sql.c_str(), f);
  std::fclose(f);
  return run(kBin + "psql -X -q -t -A -v ON_ERROR_STOP=1 -h 127.0.0.1 -p " + std::to_string(port_) +
             " -U conav -d conav -f " + file);
}

}  // namespace conav::testing
