#include "clients/common/connection.h"

#include <charconv>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "clients/common/session_stream_loop.h"

namespace conav::clients {

namespace {

std::string read_pem(const std::string& path, const char* what) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(std::string("cannot read the ") + what + " file " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

std::shared_ptr<grpc::Channel> connect(const ConnectionOptions& o,
                                       std::chrono::milliseconds timeout) {
  if (o.tls_ca.empty() && (!o.tls_cert.empty() || !o.tls_key.empty())) {
    throw std::runtime_error("--tls-cert and --tls-key need --tls-ca (TLS first)");
  }
  if (o.tls_cert.empty() != o.tls_key.empty()) {
    throw std::runtime_error("--tls-cert and --tls-key go together");
  }
  std::shared_ptr<grpc::ChannelCredentials> credentials = grpc::InsecureChannelCredentials();
  if (!o.tls_ca.empty()) {
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = read_pem(o.tls_ca, "--tls-ca");
    if (!o.tls_cert.empty()) {
      ssl.pem_cert_chain = read_pem(o.tls_cert, "--tls-cert");
      ssl.pem_private_key = read_pem(o.tls_key, "--tls-key");
    }
    credentials = grpc::SslCredentials(ssl);
  }
  // gRPC's own reconnect backoff starts at 1 s and grows past a minute; a robot or station
  // must be back within a second of its link, so keep it short.
  grpc::ChannelArguments args;
  args.SetInt(GRPC_ARG_INITIAL_RECONNECT_BACKOFF_MS, 100);
  args.SetInt(GRPC_ARG_MIN_RECONNECT_BACKOFF_MS, 100);
  args.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS, 1000);
  auto channel = grpc::CreateCustomChannel(o.server, credentials, args);
  if (!channel->WaitForConnected(std::chrono::system_clock::now() + timeout)) {
    throw std::runtime_error("no conav-server answers at " + o.server +
                             (o.tls_ca.empty() ? " (is it running? does it want TLS?)"
                                               : " over TLS (is it running? is --tls-ca its CA?)"));
  }
  return channel;
}

std::shared_ptr<grpc::Channel> connect(const std::string& address,
                                       std::chrono::milliseconds timeout) {
  ConnectionOptions o;
  o.server = address;
  return connect(o, timeout);
}

void add_api_key(grpc::ClientContext& ctx, const std::string& api_key) {
  if (!api_key.empty()) ctx.AddMetadata("x-conav-api-key", api_key);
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

std::optional<std::chrono::milliseconds> retry_after(const grpc::ClientContext& ctx) {
  const auto& md = ctx.GetServerTrailingMetadata();
  const auto it = md.find("x-conav-retry-after-ms");
  if (it == md.end()) return std::nullopt;
  const std::string text(it->second.data(), it->second.size());
  long long ms = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), ms);
  // Anything else is not the server's word: the backoff's schedule stands.
  if (ec != std::errc() || end != text.data() + text.size() || ms < 0) return std::nullopt;
  return std::chrono::milliseconds(ms);
}

bool retrying_can_change(const grpc::Status& status) {
  switch (status.error_code()) {
    case grpc::StatusCode::NOT_FOUND:
    case grpc::StatusCode::UNAUTHENTICATED:
    case grpc::StatusCode::PERMISSION_DENIED:
    case grpc::StatusCode::INVALID_ARGUMENT:
      return false;
    default:
      return true;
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
