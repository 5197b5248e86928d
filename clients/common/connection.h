#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <string>

#include <grpcpp/grpcpp.h>

#include "conav/v1/conav.grpc.pb.h"

namespace conav::clients {

/// A channel to a conav-server at `address` (host:port), insecure (loopback and trusted
/// networks; TLS is future work), waiting up to `timeout` for it to connect.
/// @throws std::runtime_error naming the address when it does not connect in time.
std::shared_ptr<grpc::Channel> connect(const std::string& address,
                                       std::chrono::milliseconds timeout = std::chrono::seconds(5));

/// Waits until `channel` is connected or `stop` reads true (checked every 200 ms, so a
/// signal still ends the caller). Streams opened on a channel that is not connected fail at
/// once and disturb its reconnection: wait here first. Returns false when stopped.
bool wait_for_link(grpc::Channel& channel, const std::atomic<bool>& stop);

/// Adds a session's id and token to a call, as the API wants them.
void authorize(grpc::ClientContext& ctx, const std::string& session_id, const std::string& token);

/// "CODE: message" for people.
std::string describe(const grpc::Status& status);

}  // namespace conav::clients
