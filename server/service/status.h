#pragma once

#include <grpcpp/grpcpp.h>

#include "server/session/service_error.h"

namespace conav::service {

/// The gRPC status an API error maps to (the codes conav.proto promises).
grpc::Status to_status(const session::ServiceError& e);

}  // namespace conav::service
