#include "clients/common/connection.h"

#include <stdexcept>
#include <thread>

#include "clients/common/session_stream_loop.h"

namespace conav::clients {

std::shared_ptr<grpc::Channel> connect(const std::string& address,
                                       std::chrono::milliseconds timeout) {
  // gRPC's own reconnect backoff starts at 1 s and grows past a minute; a robot or station
  // must be back within a second of its link, so keep it short.
  grpc::ChannelArguments args;
  args.SetInt(GRPC_ARG_INITIAL_RECONNECT_BACKOFF_MS, 100);
  args.SetInt(GRPC_ARG_MIN_RECONNECT_BACKOFF_MS, 100);
  args.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS, 1000);
  auto channel = grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(), args);
  if (!channel->WaitForConnected(std::chrono::system_clock::now() + timeout)) {
    throw std::runtime_error("no conav-server answers at " + address + " (is it running?)");
  }
  return channel;
}

bool wait_for_link(grpc::Channel& channel, const std::atomic<bool>& stop) {
  while (!stop) {
    if (channel.WaitForConnected(std::chrono::system_clock::now() +
                                 std::chrono::milliseconds(200))) {
      return true;
    }
  }
  return false;
}

void sleep_unless_stopped(std::chrono::milliseconds d, const std::atomic<bool>& stop) {
  const auto until = std::chrono::steady_clock::now() + d;
  while (!stop && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(
        std::chrono::milliseconds(20), until - std::chrono::steady_clock::now()));
  }
}

void authorize(grpc::ClientContext& ctx, const std::string& session_id, const std::string& token) {
  ctx.AddMetadata("x-conav-session", session_id);
  ctx.AddMetadata("x-conav-token", token);
}

std::string describe(const grpc::Status& status) {
  static const char* kNames[] = {"OK",
                                 "CANCELLED",
                                 "UNKNOWN",
                                 "INVALID_ARGUMENT",
                                 "DEADLINE_EXCEEDED",
                                 "NOT_FOUND",
                                 "ALREADY_EXISTS",
                                 "PERMISSION_DENIED",
                                 "RESOURCE_EXHAUSTED",
                                 "FAILED_PRECONDITION",
                                 "ABORTED",
                                 "OUT_OF_RANGE",
                                 "UNIMPLEMENTED",
                                 "INTERNAL",
                                 "UNAVAILABLE",
                                 "DATA_LOSS",
                                 "UNAUTHENTICATED"};
  const int code = static_cast<int>(status.error_code());
  const char* name = code >= 0 && code < 17 ? kNames[code] : "?";
  return std::string(name) + ": " + status.error_message();
}

}  // namespace conav::clients
