#include <atomic>

#include <grpcpp/alarm.h>

#include "proto/convert/wire_error.h"
#include "server/convert/session_wire.h"
#include "server/service/reactors.h"
#include "server/service/session_stream.h"
#include "server/service/status.h"

namespace conav::service {
namespace {

using grpc::Status;

/// Snapshots on an alarm. At any time exactly one of {alarm pending, write pending,
/// finished} holds, so OnDone (and delete) never comes while the alarm can still fire.
class WatchReactor final : public grpc::ServerWriteReactor<v1::SessionSnapshot>,
                           public StoppableStream {
 public:
  WatchReactor(CoNavService& svc, grpc::CallbackServerContext* ctx, const v1::WatchRequest* req)
      : svc_(svc) {
    std::shared_ptr<session::Session> s;
    try {
      s = authorize(svc_, ctx, session::Need::kWatch, req->session_id());
      period_ = convert::watch_period(*req);
    } catch (const session::ServiceError& e) {
      svc_.answer(ctx, svc_.failed(to_status(e)), [this](const Status& st) { finish(st); });
      return;
    } catch (const convert::WireError& e) {
      finish(svc_.failed(Status(grpc::StatusCode::INVALID_ARGUMENT, e.what())));
      return;
    }
    if (const std::optional<Status> full = add_watcher(svc_, *s)) {
      finish(*full);
      return;
    }
    session_ = std::move(s);
    svc_.add_stream(this);
    write_snapshot();  // The first at once.
  }

  void OnWriteDone(bool ok) override {
    if (const std::optional<Status> stop = state_.end_write()) {
      Finish(*stop);
      return;
    }
    if (!ok || cancelled_) {
      finish(Status::OK);
      return;
    }
    alarm_.Set(std::chrono::system_clock::now() + period_, [this](bool) { on_alarm(); });
  }

  void OnCancel() override { cancelled_ = true; }

  /// Takes effect at the next alarm or write completion: the stream never finishes while the
  /// alarm is set, so OnDone cannot come before the alarm's callback has run.
  void stop(const Status& status) override { (void)state_.request_stop_later(status); }

  const session::Session* session() const override { return session_.get(); }

  void OnDone() override {
    if (session_) {
      remove_watcher(svc_, *session_);
      svc_.remove_stream(this);
    }
    delete this;
  }

 private:
  void on_alarm() {
    if (const std::optional<Status> end = watch_ends(state_, cancelled_, *session_)) {
      finish(*end);
      return;
    }
    write_snapshot();
  }

  void finish(const Status& status) {
    if (state_.claim_finish()) Finish(status);
  }

  void write_snapshot() {
    const session::Snapshot s = session_->snapshot(&event_cursor_);
    snapshot_.Clear();
    // The path itself only when it changed.
    const bool new_path = s.info.path_id != sent_path_;
    convert::fill(s, new_path ? session_->current_path() : std::vector<geometry::Pose2>{},
                  &snapshot_);
    sent_path_ = s.info.path_id;
    if (state_.begin_write()) StartWrite(&snapshot_);
  }

  CoNavService& svc_;
  std::shared_ptr<session::Session> session_;  ///< Set once watching (and registered).
  std::atomic<bool> cancelled_{false};
  StreamState state_;
  std::chrono::nanoseconds period_{100'000'000};
  planning::NodeId sent_path_ = planning::kNoNode;
  std::uint64_t event_cursor_ = 0;  ///< This watcher's own: the events it has been sent.
  grpc::Alarm alarm_;
  v1::SessionSnapshot snapshot_;
};

}  // namespace

grpc::ServerWriteReactor<v1::SessionSnapshot>* make_watch_reactor(CoNavService& svc,
                                                                  grpc::CallbackServerContext* ctx,
                                                                  const v1::WatchRequest* req) {
  return new WatchReactor(svc, ctx, req);
}

}  // namespace conav::service
