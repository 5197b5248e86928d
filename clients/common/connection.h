#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <string>

#include <grpcpp/grpcpp.h>

#include "conav/v1/conav.grpc.pb.h"

namespace conav::clients {

/// How a client reaches conav-server: where, over TLS or not, and with which API key.
struct ConnectionOptions {
  std::string server = "127.0.0.1:50051";
  /// PEM files. TLS is on when tls_ca is set (the CA the server's certificate must chain to);
  /// tls_cert and tls_key are this client's certificate, for servers that require one.
  std::string tls_ca;
  std::string tls_cert;
  std::string tls_key;
  /// For server-wide calls (x-conav-api-key); by default $CONAV_API_KEY.
  std::string api_key;
};

/// A channel to a conav-server (TLS when options.tls_ca is set), waiting up to `timeout`
/// for it to connect.
/// @throws std::runtime_error naming the address (or a file that cannot be read) when it does
///   not connect in time.
std::shared_ptr<grpc::Channel> connect(const ConnectionOptions& options,
                                       std::chrono::milliseconds timeout = std::chrono::seconds(5));
/// The same with every other option at its default (plaintext, no key): for loopback peers
/// such as conav-load's echo process.
std::shared_ptr<grpc::Channel> connect(const std::string& address,
                                       std::chrono::milliseconds timeout = std::chrono::seconds(5));

/// Adds the API key to a server-wide call (nothing when it is empty).
void add_api_key(grpc::ClientContext& ctx, const std::string& api_key);

/// Waits until `channel` is connected or `stop` reads true (checked every 200 ms, so a
/// signal still ends the caller). Streams opened on a channel that is not connected fail at
/// once and disturb its reconnection: wait here first. Returns false when stopped.
bool wait_for_link(grpc::Channel& channel, const std::atomic<bool>& stop);

/// Adds a session's id and token to a call, as the API wants them.
void authorize(grpc::ClientContext& ctx, const std::string& session_id, const std::string& token);

/// "CODE: message" for people.
std::string describe(const grpc::Status& status);

}  // namespace conav::clients
