#pragma once

#include <string>

#include <sys/types.h>

namespace conav::load {

/// `conav-load serve-echo` as a child process on a free loopback port, for a baseline that
/// is a process of its own like conav-server; stopped (SIGTERM, then waited for) when this is
/// destroyed.
class EchoProcess {
 public:
  /// @throws std::runtime_error when it cannot start or does not say where it listens.
  EchoProcess();
  ~EchoProcess();
  EchoProcess(const EchoProcess&) = delete;
  EchoProcess& operator=(const EchoProcess&) = delete;

  const std::string& address() const { return address_; }

 private:
  pid_t pid_ = -1;
  std::string address_;
};

/// The line serve-echo prints once it listens, before the address.
inline constexpr const char* kEchoListeningLine = "conav-load: echo listening on ";

}  // namespace conav::load
