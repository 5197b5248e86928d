#pragma once

#include <memory>
#include <string>
#include <vector>

#include <grpcpp/support/server_interceptor.h>

namespace conav::app {

/// Interceptors that put `x-conav-replica: NAME` in the initial metadata of every reply, so a
/// client (or a test) behind a load balancer sees which replica served it. Not on the Pilot
/// and Robot streams, whose handlers add it themselves (per-message interceptor cost).
std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>> replica_header(
    const std::string& name);

/// The host name (gethostname), or "conav-server" when it has none.
std::string host_name();

}  // namespace conav::app
