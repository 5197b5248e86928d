#pragma once

#include <string>

namespace conav::testing {

/// A PostgreSQL server of the test's own: the newest of Debian's postgresql-N binaries, a fresh
/// data directory in a temporary folder, on a free loopback port, with trust authentication for the
/// user "conav" and a database "conav"; run as the unprivileged user postgres when the test runs as
/// root (PostgreSQL refuses root). The postmaster is the test's own child and dies with it
/// (PR_SET_PDEATHSIG) however the test ends; stopped and deleted by the destructor.
class PostgresServer {
 public:
  /// Starts it (about 3 s). @throws std::runtime_error with the tools' output.
  PostgresServer();
  ~PostgresServer();
  PostgresServer(const PostgresServer&) = delete;
  PostgresServer& operator=(const PostgresServer&) = delete;

  /// postgresql://conav@127.0.0.1:PORT/conav
  std::string url() const;
  int port() const { return port_; }
  /// Stops it at once (as a crash would) and starts it again on the same port and data.
  void stop();
  void start();
  /// Runs SQL through psql; its output. @throws std::runtime_error when psql fails.
  std::string psql(const std::string& sql) const;

 private:
  std::string as_owner(const std::string& command) const;
  std::string dir_;
  int port_ = 0;
  int pid_ = -1;  ///< The postmaster, this process's child.
  bool running_ = false;
};

/// True when this machine has the PostgreSQL server binaries.
bool have_postgres_server();

}  // namespace conav::testing
