#include <chrono>

#include "server/convert/stream_wire.h"
#include "server/service/reactors.h"
#include "server/service/session_stream.h"

namespace conav::service {
namespace {

using grpc::Status;
using grpc::StatusCode;

class PilotReactor final : public grpc::ServerBidiReactor<v1::PilotCommand, v1::GuidanceReply>,
                           public StoppableStream {
 public:
  PilotReactor(CoNavService& svc, grpc::CallbackServerContext* ctx) : svc_(svc) {
    Opened opened = open_stream(svc_, ctx, &session::Session::attach_pilot, "pilot");
    if (const Status* refused = std::get_if<Status>(&opened)) {
      svc_.answer(ctx, *refused, [this](const Status& s) { finish(s); });
      return;
    }
    session_ = std::get<std::shared_ptr<session::Session>>(std::move(opened));
    svc_.add_stream(this);
    StartRead(&command_);
  }

  void OnReadDone(bool ok) override {
    if (!ok) {
      // The station closed its side. Free the session before the OK reaches it, so that a
      // station reconnecting at once is never told the session has a pilot already.
      release();
      finish(Status::OK);
      return;
    }
    if (session_->closed()) {
      finish(closed_status(*session_));
      return;
    }
    const auto t0 = std::chrono::steady_clock::now();
    convert::clear_for_reuse(&reply_);
    reply_.set_seq(command_.seq());
    reply_.set_command_stamp_s(command_.stamp_s());
    const convert::WireProblem problem = convert::pilot_command_problem(command_);
    if (problem) {
      reply_.set_rejected(true);
      reply_.set_no_force(true);
      reply_.set_reject_reason(problem.message);
      if (svc_.hooks().on_rejected) svc_.hooks().on_rejected("pilot", problem.reason);
      session_->note_rejected();
    } else {
      const session::PilotResult r = session_->guide(convert::from_proto(command_));
      convert::fill(r, &reply_);
      if (r.robot_lost && svc_.hooks().on_rejected) svc_.hooks().on_rejected("pilot", "robot_lost");
      if (r.late && svc_.hooks().on_rejected) svc_.hooks().on_rejected("pilot", "late");
    }
    const double us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    reply_.set_compute_time_us(us);
    if (svc_.hooks().on_pilot_command) svc_.hooks().on_pilot_command(us);
    if (svc_.hooks().on_pilot_exchange) svc_.hooks().on_pilot_exchange(*session_, command_, reply_);
    if (state_.begin_write()) StartWrite(&reply_);
  }

  void OnWriteDone(bool ok) override {
    if (const std::optional<Status> stop = state_.end_write()) {
      Finish(*stop);
      return;
    }
    if (!ok) {
      finish(Status(StatusCode::CANCELLED, "the station went away"));
      return;
    }
    StartRead(&command_);
  }

  void stop(const Status& status) override {
    if (const std::optional<Status> now = state_.request_stop(status)) Finish(*now);
  }

  const session::Session* session() const override { return session_.get(); }

  void OnDone() override {
    if (session_) {
      release();
      svc_.remove_stream(this);
    }
    delete this;
  }

 private:
  void finish(const Status& status) {
    if (state_.claim_finish()) Finish(status);
  }
  /// Frees the session for the next stream of this kind (once).
  void release() {
    if (!released_) {
      session_->detach_pilot();
      svc_.manager().release(*session_);
    }
    released_ = true;
  }

  CoNavService& svc_;
  std::shared_ptr<session::Session> session_;  ///< Set once attached (and registered).
  bool released_ = false;  ///< Touched by OnReadDone and OnDone only, which gRPC orders.
  StreamState state_;
  v1::PilotCommand command_;
  v1::GuidanceReply reply_;
};

}  // namespace

grpc::ServerBidiReactor<v1::PilotCommand, v1::GuidanceReply>* make_pilot_reactor(
    CoNavService& svc, grpc::CallbackServerContext* ctx) {
  return new PilotReactor(svc, ctx);
}

}  // namespace conav::service
