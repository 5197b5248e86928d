#pragma once

#include <memory>
#include <string>

#include <grpcpp/grpcpp.h>

#include "conav/v1/echo.grpc.pb.h"

namespace conav::load {

/// conav.v1.Echo on the callback API: each command answered at once with a GuidanceReply of
/// full size (every field set). `conav-load serve-echo` runs it as a process of its own, so
/// that it is measured as conav-server is.
class EchoServer {
 public:
  /// Listens on `listen` (host:port; port 0 picks a free one).
  /// @throws std::runtime_error when it cannot listen there.
  explicit EchoServer(const std::string& listen);
  ~EchoServer();
  /// The address bound, with the port chosen.
  const std::string& address() const { return address_; }
  void wait() { server_->Wait(); }
  void shutdown();

 private:
  class Service;
  std::unique_ptr<Service> service_;
  std::unique_ptr<grpc::Server> server_;
  std::string address_;
};

/// conav-load serve-echo: the echo service on `listen` until SIGINT or SIGTERM; says its
/// address on stdout (kEchoListeningLine). Returns the exit code.
int serve_echo(const std::string& listen);

}  // namespace conav::load
