#include "server/convert/stream_wire.h"
#include "server/service/reactors.h"
#include "server/service/session_stream.h"

namespace conav::service {
namespace {

using grpc::Status;
using grpc::StatusCode;

class RobotReactor final : public grpc::ServerBidiReactor<v1::RobotState, v1::DriveCommand>,
                           public StoppableStream {
 public:
  RobotReactor(CoNavService& svc, grpc::CallbackServerContext* ctx) : svc_(svc) {
    Opened opened = open_stream(svc_, ctx, &session::Session::attach_robot, "robot");
    if (const Status* refused = std::get_if<Status>(&opened)) {
      svc_.answer(ctx, *refused, [this](const Status& s) { finish(s); });
      return;
    }
    session_ = std::get<std::shared_ptr<session::Session>>(std::move(opened));
    svc_.add_stream(this);
    StartRead(&state_in_);
  }

  void OnReadDone(bool ok) override {
    if (!ok) {
      release();  // Before the OK reaches the robot: it may reconnect at once.
      finish(Status::OK);
      return;
    }
    if (session_->closed()) {
      if (state_.claim_finish()) finish_with_zero_twist(closed_status(*session_));
      return;
    }
    convert::clear_for_reuse(&command_);
    const convert::WireProblem problem = convert::robot_state_problem(state_in_);
    if (problem) {
      command_.set_rejected(true);
      command_.set_reject_reason(problem.message);
      if (svc_.hooks().on_rejected) svc_.hooks().on_rejected("robot", problem.reason);
      command_.set_pilot_stale(true);
    } else {
      convert::fill(session_->drive(convert::from_proto(state_in_)), &command_);
    }
    command_.set_seq(state_in_.seq());
    if (svc_.hooks().on_robot_exchange)
      svc_.hooks().on_robot_exchange(*session_, state_in_, command_);
    if (state_.begin_write()) StartWrite(&command_);
  }

  void OnWriteDone(bool ok) override {
    if (const std::optional<Status> stop = state_.end_write()) {
      finish_with_zero_twist(*stop);
      return;
    }
    if (!ok) {
      finish(Status(StatusCode::CANCELLED, "the robot went away"));
      return;
    }
    StartRead(&state_in_);
  }

  /// A zero twist first, so the base stops even if it ignores the stream's end.
  void stop(const Status& status) override {
    if (const std::optional<Status> now = state_.request_stop(status)) finish_with_zero_twist(*now);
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
  /// After claiming the finish (the caller holds the right to it).
  void finish_with_zero_twist(const Status& status) {
    stop_command_.Clear();
    stop_command_.set_pilot_stale(true);
    StartWriteAndFinish(&stop_command_, grpc::WriteOptions(), status);
  }
  void finish(const Status& status) {
    if (state_.claim_finish()) Finish(status);
  }
  /// Frees the session for the next stream of this kind (once).
  void release() {
    if (!released_) {
      session_->detach_robot();
      svc_.manager().release(*session_);
    }
    released_ = true;
  }

  CoNavService& svc_;
  std::shared_ptr<session::Session> session_;  ///< Set once attached (and registered).
  bool released_ = false;  ///< Touched by OnReadDone and OnDone only, which gRPC orders.
  StreamState state_;
  v1::RobotState state_in_;
  v1::DriveCommand command_;
  v1::DriveCommand stop_command_;
};

}  // namespace

grpc::ServerBidiReactor<v1::RobotState, v1::DriveCommand>* make_robot_reactor(
    CoNavService& svc, grpc::CallbackServerContext* ctx) {
  return new RobotReactor(svc, ctx);
}

}  // namespace conav::service
