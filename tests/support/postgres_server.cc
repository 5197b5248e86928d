#include "tests/support/postgres_server.h"

#include "tests/support/free_port.h"

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace conav::testing {
namespace {

const std::string kBin = "/usr/lib/postgresql/15/bin/";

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

}  // namespace

bool have_postgres_server() { return std::filesystem::exists(kBin + "pg_ctl"); }

std::string PostgresServer::as_owner(const std::string& command) const {
  // Single quotes inside are the caller's to avoid: the command goes through one more shell.
  return ::geteuid() == 0 ? "runuser -u postgres -- sh -c '" + command + "'" : command;
}

PostgresServer::PostgresServer() {
  char tmpl[] = "/tmp/conav-pg-XXXXXX";
  if (!::mkdtemp(tmpl)) throw std::runtime_error("mkdtemp failed");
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
  // fsync off: a test's database need not survive a power cut, and it is much faster.
  run(as_owner(kBin + "pg_ctl -D " + dir_ + "/data -l " + dir_ + "/log -w -t 30 -o \"-p " +
               std::to_string(port_) + " -k " + dir_ +
               " -c listen_addresses=127.0.0.1 -c fsync=off\" start"));
  running_ = true;
}

void PostgresServer::stop() {
  if (!running_) return;
  running_ = false;
  run(as_owner(kBin + "pg_ctl -D " + dir_ + "/data -m immediate -w stop"));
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
