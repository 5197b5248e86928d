#pragma once

#include <memory>
#include <string>

#include <grpcpp/grpcpp.h>

#include "conav/v1/echo.grpc.pb.h"

namespace conav::load {

/// conav.v1.Echo on the callback API, in this process, on a free loopback port: each command
/// answered at once with a GuidanceReply of full size (every field set).
class EchoServer {
 public:
  EchoServer();
  ~EchoServer();
  const std::string& address() const { return address_; }

 private:
  class Service;
  std::unique_ptr<Service> service_;
  std::unique_ptr<grpc::Server> server_;
  std::string address_;
};

}  // namespace conav::load
