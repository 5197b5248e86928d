#include "clients/load/echo_server.h"

#include <csignal>
#include <cstdio>

#include "clients/load/echo_process.h"

namespace conav::load {

namespace {

v1::GuidanceReply full_reply() {
  v1::GuidanceReply r;
  for (v1::Vector2* v : {r.mutable_force_n(), r.mutable_u_clf_mps(), r.mutable_u_cbf_mps(),
                         r.mutable_temp_goal_m()}) {
    v->set_x(1.25);
    v->set_y(-0.75);
  }
  r.set_force_linear_n(0.5);
  r.set_force_angular_n(-0.25);
  r.set_path_id(1234);
  r.set_compute_time_us(1.5);
  return r;
}

class EchoReactor final : public grpc::ServerBidiReactor<v1::PilotCommand, v1::GuidanceReply> {
 public:
  EchoReactor() : reply_(full_reply()) { StartRead(&in_); }
  void OnReadDone(bool ok) override {
    if (!ok) {
      Finish(grpc::Status::OK);
      return;
    }
    reply_.set_seq(in_.seq());
    StartWrite(&reply_);
  }
  void OnWriteDone(bool ok) override {
    if (!ok) {
      Finish(grpc::Status::CANCELLED);
      return;
    }
    StartRead(&in_);
  }
  void OnDone() override { delete this; }

 private:
  v1::PilotCommand in_;
  v1::GuidanceReply reply_;
};

}  // namespace

class EchoServer::Service final : public v1::Echo::CallbackService {
  grpc::ServerBidiReactor<v1::PilotCommand, v1::GuidanceReply>* Echo(
      grpc::CallbackServerContext*) override {
    return new EchoReactor();
  }
};

EchoServer::EchoServer(const std::string& listen) : service_(std::make_unique<Service>()) {
  int port = 0;
  grpc::ServerBuilder b;
  b.AddListeningPort(listen, grpc::InsecureServerCredentials(), &port);
  b.RegisterService(service_.get());
  server_ = b.BuildAndStart();
  if (!server_ || port == 0) throw std::runtime_error("the echo server cannot listen on " + listen);
  address_ = listen.substr(0, listen.rfind(':')) + ":" + std::to_string(port);
}

void EchoServer::shutdown() { server_->Shutdown(std::chrono::system_clock::now()); }

EchoServer::~EchoServer() { shutdown(); }

int serve_echo(const std::string& listen) {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  std::signal(SIGPIPE, SIG_IGN);  // The parent may close our stdout once it has the address.
  EchoServer echo(listen);
  std::printf("%s%s\n", kEchoListeningLine, echo.address().c_str());
  std::fflush(stdout);
  int sig = 0;
  sigwait(&signals, &sig);
  echo.shutdown();
  return 0;
}

}  // namespace conav::load
