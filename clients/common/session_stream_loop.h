#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include <grpcpp/grpcpp.h>

#include "clients/common/connection.h"
#include "conav/v1/conav.grpc.pb.h"

namespace conav::clients {

/// The one rule by which device clients ask for their session's stream again: 100 ms after a
/// stream ends; after every attempt that carried nothing (the server refused it, or the link
/// broke at once), twice the last wait, up to 2 s; back to 100 ms once a stream has carried
/// messages. It sits on top of gRPC's own reconnect backoff for the TCP link (kept between
/// 100 ms and 1 s by connect()): this one paces how often a refused stream is asked again, so
/// a robot is back within 100 ms of a blip and a refused one does not hammer the server.
/// A refusal that says when to ask again (another replica's lease, conav.proto's
/// "x-conav-retry-after-ms") is asked again then, a moment after: sooner is refused again,
/// later is a longer failover.
class Backoff {
 public:
  static constexpr std::chrono::milliseconds kFirst{100};
  static constexpr std::chrono::milliseconds kMax{2000};
  /// After the time the server said: for the store's clock to pass the lease's end.
  static constexpr std::chrono::milliseconds kAfterRetryAfter{25};

  /// The wait before the next attempt, given whether the last one streamed and what the
  /// server said about when to ask again.
  std::chrono::milliseconds next(bool streamed,
                                 std::optional<std::chrono::milliseconds> retry_after = {}) {
    if (streamed) wait_ = kFirst;
    const std::chrono::milliseconds now = wait_;
    wait_ = std::min(wait_ * 2, kMax);
    if (retry_after) {
      return std::clamp(*retry_after + kAfterRetryAfter, std::chrono::milliseconds(0), kMax);
    }
    return now;
  }

 private:
  std::chrono::milliseconds wait_ = kFirst;
};

/// The server's "x-conav-retry-after-ms" on a finished call, if it sent a usable one.
std::optional<std::chrono::milliseconds> retry_after(const grpc::ClientContext& ctx);

/// Sleeps `d`, or less when `stop` turns true (checked every 20 ms).
void sleep_unless_stopped(std::chrono::milliseconds d, const std::atomic<bool>& stop);

/// A session's credentials as a device client holds them.
struct SessionLogin {
  std::string session_id;
  std::string token;
};

/// Whether retrying could ever change `status`: UNAVAILABLE (a server down, a lease held
/// elsewhere), a cut link, a stream that ended can heal; NOT_FOUND, UNAUTHENTICATED,
/// PERMISSION_DENIED and INVALID_ARGUMENT say the credentials or the session are wrong, and
/// asking again with the same ones only gets the same answer (later, once throttled).
bool retrying_can_change(const grpc::Status& status);

/// The device clients' loop: until `stop`, wait for the link, open the session's stream with
/// its credentials (`open(stub, ctx)` returns the stream), run `body(stream, ctx)` until the
/// stream ends or `stop` (it returns whether the stream carried anything; it must not cancel
/// `ctx` unless stopping, or the server's answer is lost to CANCELLED), end the stream, say
/// why on stderr with the server's status as it came, back off (Backoff) and resume the same
/// session. Returns OK once stopped, or the server's answer when retrying cannot change it
/// (retrying_can_change), said on stderr; the client then exits non-zero.
template <class Open, class Body>
grpc::Status run_session_stream(const std::shared_ptr<grpc::Channel>& channel,
                                const SessionLogin& login, const std::atomic<bool>& stop,
                                const char* program, Open open, Body body) {
  Backoff backoff;
  while (!stop) {
    if (!wait_for_link(*channel, stop)) return grpc::Status::OK;
    auto stub = v1::CoNav::NewStub(channel);
    grpc::ClientContext ctx;
    authorize(ctx, login.session_id, login.token);
    auto stream = open(*stub, ctx);
    const bool streamed = body(*stream, ctx);
    if (stop) ctx.TryCancel();  // Only then: a stream that ended by itself keeps its status.
    const grpc::Status status = stream->Finish();
    if (stop) return grpc::Status::OK;
    if (!retrying_can_change(status)) {
      std::fprintf(stderr, "%s: error: the server refused session '%s': %s; not retrying\n",
                   program, login.session_id.c_str(), describe(status).c_str());
      return status;
    }
    const std::chrono::milliseconds wait = backoff.next(streamed, retry_after(ctx));
    std::fprintf(stderr, "%s: stream ended (%s); reconnecting in %lld ms\n", program,
                 describe(status).c_str(), static_cast<long long>(wait.count()));
    sleep_unless_stopped(wait, stop);
  }
  return grpc::Status::OK;
}

}  // namespace conav::clients
