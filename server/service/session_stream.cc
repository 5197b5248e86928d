#include "server/service/session_stream.h"

#include <cmath>
#include <string_view>

#include "server/service/status.h"

namespace conav::service {
namespace {
constexpr std::string_view kRetryAfterMsKey = "x-conav-retry-after-ms";  // conav.proto's.
}  // namespace

using grpc::Status;
using grpc::StatusCode;

bool StreamState::claim_finish() {
  const std::lock_guard lock(mutex_);
  if (finished_) return false;
  finished_ = true;
  return true;
}

bool StreamState::begin_write() {
  const std::lock_guard lock(mutex_);
  if (finished_) return false;
  writing_ = true;
  return true;
}

std::optional<Status> StreamState::end_write() {
  const std::lock_guard lock(mutex_);
  writing_ = false;
  if (!stop_pending_ || finished_) return std::nullopt;
  finished_ = true;
  return pending_;
}

std::optional<Status> StreamState::request_stop(const Status& status) {
  const std::lock_guard lock(mutex_);
  if (finished_ || stop_pending_) return std::nullopt;
  if (writing_) {
    stop_pending_ = true;
    pending_ = status;
    return std::nullopt;
  }
  finished_ = true;
  return status;
}

bool StreamState::request_stop_later(const Status& status) {
  const std::lock_guard lock(mutex_);
  if (finished_ || stop_pending_) return false;
  stop_pending_ = true;
  pending_ = status;
  return true;
}

bool StreamState::stop_requested() {
  const std::lock_guard lock(mutex_);
  return stop_pending_;
}

Status StreamState::pending() {
  const std::lock_guard lock(mutex_);
  return pending_;
}

std::string metadata(const grpc::CallbackServerContext* ctx, const char* key) {
  const auto& md = ctx->client_metadata();
  const auto it = md.find(key);
  return it == md.end() ? std::string() : std::string(it->second.data(), it->second.size());
}

std::shared_ptr<session::Session> authorize(CoNavService& svc,
                                            const grpc::CallbackServerContext* ctx,
                                            session::Need need,
                                            const std::string& body_session_id) {
  session::SessionCredentials c{metadata(ctx, "x-conav-session"), metadata(ctx, "x-conav-token"),
                                metadata(ctx, "x-conav-api-key")};
  if (!body_session_id.empty() && body_session_id != c.session_id) {
    throw session::ServiceError(session::ErrorCode::kInvalidArgument,
                                "the request names session '" + body_session_id +
                                    "' but x-conav-session says '" + c.session_id + "'");
  }
  return svc.manager().authorize(c, need);
}

session::Caller caller(CoNavService& svc, const grpc::CallbackServerContext* ctx) {
  return svc.manager().caller(metadata(ctx, "x-conav-api-key"));
}

Opened open_stream(CoNavService& svc, grpc::CallbackServerContext* ctx,
                   bool (session::Session::*attach)(), const char* kind) {
  // The pilot's and the robot's streams name their replica themselves: an interceptor on
  // them would run on every message, ~2 us of CPU a command (docs/threading.md), so
  // conav-server's replica_header() leaves these two methods alone.
  if (const std::string& name = svc.manager().params().replica_name; !name.empty()) {
    ctx->AddInitialMetadata("x-conav-replica", name);
  }
  std::shared_ptr<session::Session> s;
  try {
    s = authorize(svc, ctx, session::Need::kDrive);
  } catch (const session::ServiceError& e) {
    return svc.failed(to_status(e));
  }
  if (svc.shutting_down()) return Status(StatusCode::UNAVAILABLE, "the server is shutting down");
  try {
    s = svc.manager().claim(s);  // One replica at a time drives a session.
  } catch (const session::ServiceError& e) {
    if (e.retry_after_s() >= 0.0) {
      // Clients ask again then (clients/common/session_stream_loop.h): in whole ms, rounded
      // up so that they do not come a moment too soon.
      ctx->AddTrailingMetadata(
          std::string(kRetryAfterMsKey),
          std::to_string(static_cast<long long>(std::ceil(e.retry_after_s() * 1e3))));
    }
    return svc.failed(to_status(e));
  }
  if (!((*s).*attach)()) {
    svc.manager().release(*s);
    return svc.failed(Status(StatusCode::FAILED_PRECONDITION,
                             "session '" + s->id() + "' has a " + kind +
                                 " stream already (or is closed); one at a time"));
  }
  return s;
}

std::optional<Status> add_watcher(CoNavService& svc, session::Session& s) {
  if (!svc.add_watcher()) {
    return svc.failed(Status(StatusCode::RESOURCE_EXHAUSTED,
                             "the server has its limit of watchers; try again later"));
  }
  if (!s.add_watcher(svc.manager().params().max_watchers_per_session)) {
    svc.remove_watcher();
    return svc.failed(Status(StatusCode::RESOURCE_EXHAUSTED,
                             "session '" + s.id() + "' has its limit of watchers"));
  }
  return std::nullopt;
}

void remove_watcher(CoNavService& svc, session::Session& s) {
  s.remove_watcher();
  svc.remove_watcher();
}

std::optional<Status> watch_ends(StreamState& state, bool cancelled, const session::Session& s) {
  if (state.stop_requested()) return state.pending();
  if (cancelled) return Status::OK;
  if (s.closed()) return closed_status(s);
  return std::nullopt;
}

Status closed_status(const session::Session& s) {
  if (s.handed_over()) {
    // Not an end: the client asks again, and reaches the replica that serves it now.
    return Status(StatusCode::UNAVAILABLE,
                  "session '" + s.id() + "' is served by another replica now; reconnect");
  }
  return Status(StatusCode::CANCELLED, "session '" + s.id() + "' was closed");
}

}  // namespace conav::service
