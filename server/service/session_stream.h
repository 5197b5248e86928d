#pragma once

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <variant>

#include <grpcpp/grpcpp.h>

#include "server/service/conav_service.h"

namespace conav::service {

/// The shared skeleton of the three stream reactors: finishing once, from any thread, and
/// never while a write is in flight. Decisions are taken under the mutex and acted on outside
/// it: gRPC may run OnDone (which deletes the reactor) as soon as Finish is called, so nothing
/// of the reactor, its mutex included, may be touched after Finish, and no gRPC call is made
/// with the mutex held.
class StreamState {
 public:
  /// True when the caller must now call Finish (exactly once across all callers).
  bool claim_finish();
  /// Before a write: false when the stream is finished (do not write).
  bool begin_write();
  /// After a write: the status to finish with now if a stop came during it.
  std::optional<grpc::Status> end_write();
  /// From another thread: the status to finish with now, or nothing (a write is in flight
  /// and end_write() will return it, or it is finished already).
  std::optional<grpc::Status> request_stop(const grpc::Status& status);
  /// Records a stop for the owner to act on at its next step (never finishes here).
  bool request_stop_later(const grpc::Status& status);
  bool stop_requested();
  grpc::Status pending();

 private:
  std::mutex mutex_;
  bool writing_ = false;
  bool finished_ = false;
  bool stop_pending_ = false;
  grpc::Status pending_;
};

/// A metadata value of the call, or "" when absent.
std::string metadata(const grpc::CallbackServerContext* ctx, const char* key);

/// The session named by the call's x-conav-session metadata, if the call's credential
/// (x-conav-token, or x-conav-api-key) allows `need`. A non-empty `body_session_id` must name
/// the same session.
/// @throws session::ServiceError as SessionManager::authorize, or kInvalidArgument.
std::shared_ptr<session::Session> authorize(CoNavService& svc,
                                            const grpc::CallbackServerContext* ctx,
                                            session::Need need,
                                            const std::string& body_session_id = "");
/// The caller of a server-wide call (x-conav-api-key).
/// @throws session::ServiceError as SessionManager::caller.
session::Caller caller(CoNavService& svc, const grpc::CallbackServerContext* ctx);

/// What opening a session's stream gives: the session, or the status to finish with.
using Opened = std::variant<std::shared_ptr<session::Session>, grpc::Status>;

/// The checks every session stream makes before its first read: the session token, shutdown,
/// and one stream of each kind per session (`attach` claims it; `kind` names it).
Opened open_stream(CoNavService& svc, grpc::CallbackServerContext* ctx,
                   bool (session::Session::*attach)(), const char* kind);

/// Counts a watching stream (Watch, WatchCamera) against server.max_watchers and the
/// session's max_watchers_per_session: nothing when it may watch, else the status to finish
/// with (counted nowhere).
std::optional<grpc::Status> add_watcher(CoNavService& svc, session::Session& s);
/// Its end: both counts down.
void remove_watcher(CoNavService& svc, session::Session& s);

/// Why a watching stream ends at its next step: a stop asked for (its status), the client
/// gone (OK), or its session closed (closed_status); nothing while it goes on.
std::optional<grpc::Status> watch_ends(StreamState& state, bool cancelled,
                                       const session::Session& s);

/// The session of a closed session's stream ends with this.
grpc::Status closed_status(const session::Session& s);

}  // namespace conav::service
