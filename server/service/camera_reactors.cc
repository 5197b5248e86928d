// The camera's two streams: the robot's frames in (Camera), the session's latest out
// (WatchCamera). Neither touches the session's own lock: frames go through CameraSlots.
#include <atomic>
#include <chrono>
#include <cmath>

#include <grpcpp/alarm.h>

#include "proto/convert/wire_limits.h"
#include "server/service/reactors.h"
#include "server/service/session_stream.h"
#include "server/service/status.h"

namespace conav::service {
namespace {

using grpc::Status;
using grpc::StatusCode;

double unix_now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

/// What is wrong with a frame off the wire, or "" when nothing is.
std::string frame_problem(const v1::CameraFrame& f) {
  if (f.data().empty() || f.data().size() > convert::kMaxCameraFrameBytes) {
    return "camera frame data must be 1 byte to 1 MiB, got " + std::to_string(f.data().size());
  }
  if (f.format().size() > convert::kMaxCameraFormatBytes) return "camera frame format too long";
  for (const double t : {f.image_stamp_s(), f.sent_s()}) {
    if (!std::isfinite(t) || t <= 0.0) return "camera frame stamps must be finite and > 0";
  }
  return "";
}

class CameraReactor final : public grpc::ServerReadReactor<v1::CameraFrame>,
                            public StoppableStream {
 public:
  CameraReactor(CoNavService& svc, grpc::CallbackServerContext* ctx, v1::CameraSummary* summary)
      : svc_(svc), summary_(summary) {
    try {
      session_ = authorize(svc_, ctx, session::Need::kDrive);
    } catch (const session::ServiceError& e) {
      svc_.answer(ctx, svc_.failed(to_status(e)), [this](const Status& st) { finish(st); });
      return;
    }
    if (svc_.shutting_down()) {
      session_.reset();  // Before Finish: OnDone may come at once.
      finish(Status(StatusCode::UNAVAILABLE, "the server is shutting down"));
      return;
    }
    svc_.add_stream(this);
    read_next();
  }

  void OnReadDone(bool ok) override {
    // A read in flight counts as StreamState's write: a stop that came during it is acted on
    // now, and no read starts after a Finish.
    if (const std::optional<Status> stop = state_.end_write()) {
      Finish(*stop);
      return;
    }
    if (!ok) {
      finish(Status::OK);
      return;
    }
    if (session_->closed()) {
      finish(closed_status(*session_));
      return;
    }
    if (const std::string problem = frame_problem(in_); !problem.empty()) {
      finish(svc_.failed(Status(StatusCode::INVALID_ARGUMENT, problem)));
      return;
    }
    const session::TimePoint now = svc_.manager().clock().now();
    const auto min_gap = std::chrono::duration<double>(1.0 / convert::kMaxCameraFps);
    if (last_kept_ && now - *last_kept_ < min_gap) {
      summary_->set_dropped_too_fast(summary_->dropped_too_fast() + 1);
    } else {
      last_kept_ = now;
      in_.set_received_s(unix_now_s());
      auto frame = std::make_shared<v1::CameraFrame>(std::move(in_));
      in_ = v1::CameraFrame();
      svc_.cameras().put(session_->id(), frame, this);
      if (svc_.hooks().on_camera) svc_.hooks().on_camera(*session_, *frame);
      summary_->set_accepted(summary_->accepted() + 1);
    }
    read_next();
  }

  /// Takes effect when the read in flight completes (the next frame, or the robot's end).
  void stop(const Status& status) override {
    if (const std::optional<Status> now = state_.request_stop(status)) Finish(*now);
  }
  const session::Session* session() const override { return session_.get(); }

  void OnDone() override {
    if (session_) {
      svc_.cameras().clear(session_->id(), this);
      svc_.remove_stream(this);
    }
    delete this;
  }

 private:
  void read_next() {
    if (state_.begin_write()) StartRead(&in_);
  }
  void finish(const Status& status) {
    if (state_.claim_finish()) Finish(status);
  }

  CoNavService& svc_;
  v1::CameraSummary* summary_;
  std::shared_ptr<session::Session> session_;
  StreamState state_;
  std::optional<session::TimePoint> last_kept_;
  v1::CameraFrame in_;
};

/// The latest frame, each once: a short alarm looks for a newer one while no write is in
/// flight, so a slow reader gets the newest when it is ready and never a backlog. At any time
/// exactly one of {alarm pending, write pending, finished} holds (as WatchReactor).
class WatchCameraReactor final : public grpc::ServerWriteReactor<v1::CameraFrame>,
                                 public StoppableStream {
 public:
  /// How often an idle stream looks for a new frame: what it adds to a frame's latency.
  static constexpr std::chrono::milliseconds kPoll{5};

  WatchCameraReactor(CoNavService& svc, grpc::CallbackServerContext* ctx,
                     const v1::WatchCameraRequest* req)
      : svc_(svc) {
    std::shared_ptr<session::Session> s;
    try {
      s = authorize(svc_, ctx, session::Need::kWatch, req->session_id());
    } catch (const session::ServiceError& e) {
      svc_.answer(ctx, svc_.failed(to_status(e)), [this](const Status& st) { finish(st); });
      return;
    }
    if (const std::optional<Status> full = add_watcher(svc_, *s)) {
      finish(*full);
      return;
    }
    session_ = std::move(s);
    svc_.add_stream(this);
    look();
  }

  void OnWriteDone(bool ok) override {
    if (const std::optional<Status> stop = state_.end_write()) {
      Finish(*stop);
      return;
    }
    sending_.reset();
    if (!ok || cancelled_) {
      finish(Status::OK);
      return;
    }
    look();
  }

  void OnCancel() override { cancelled_ = true; }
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
  /// Writes the newest frame if there is one this stream has not sent, else sets the alarm.
  void look() {
    if (const std::optional<Status> end = watch_ends(state_, cancelled_, *session_)) {
      finish(*end);
      return;
    }
    CameraSlots::Latest l = svc_.cameras().latest(session_->id());
    if (l.frame && l.number != sent_) {
      sent_ = l.number;
      sending_ = std::move(l.frame);
      if (state_.begin_write()) StartWrite(sending_.get());
      return;
    }
    alarm_.Set(std::chrono::system_clock::now() + kPoll, [this](bool) { look(); });
  }

  void finish(const Status& status) {
    if (state_.claim_finish()) Finish(status);
  }

  CoNavService& svc_;
  std::shared_ptr<session::Session> session_;
  std::atomic<bool> cancelled_{false};
  StreamState state_;
  std::uint64_t sent_ = 0;
  std::shared_ptr<const v1::CameraFrame> sending_;  ///< Kept alive while it is written.
  grpc::Alarm alarm_;
};

}  // namespace

grpc::ServerReadReactor<v1::CameraFrame>* make_camera_reactor(CoNavService& svc,
                                                              grpc::CallbackServerContext* ctx,
                                                              v1::CameraSummary* summary) {
  return new CameraReactor(svc, ctx, summary);
}

grpc::ServerWriteReactor<v1::CameraFrame>* make_watch_camera_reactor(
    CoNavService& svc, grpc::CallbackServerContext* ctx, const v1::WatchCameraRequest* req) {
  return new WatchCameraReactor(svc, ctx, req);
}

}  // namespace conav::service
