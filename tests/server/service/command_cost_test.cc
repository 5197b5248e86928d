// What a pilot command costs the server beyond gRPC's own: heap allocations counted across a
// whole stream on a real gRPC server over loopback, against a bare echo service on the same
// server answering the same commands with a reply of the same size (gRPC's own allocations,
// which conav cannot remove).
#include <chrono>
#include <thread>

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include "conav/v1/echo.grpc.pb.h"
#include "server/core/planning/plan_tree.h"
#include "server/service/conav_service.h"
#include "tests/support/allocation_counter.h"

namespace conav::service {
namespace {

using namespace std::chrono_literals;

/// The baseline: each command answered at once, the reply reused (as conav-load's echo).
class EchoReactor final : public grpc::ServerBidiReactor<v1::PilotCommand, v1::GuidanceReply> {
 public:
  explicit EchoReactor(const v1::GuidanceReply& like) : reply_(like) { StartRead(&in_); }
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

class EchoService final : public v1::Echo::CallbackService {
 public:
  v1::GuidanceReply like;  ///< What the echo answers with: a conav reply, as big.
  grpc::ServerBidiReactor<v1::PilotCommand, v1::GuidanceReply>* Echo(
      grpc::CallbackServerContext*) override {
    return new EchoReactor(like);
  }
};

v1::PilotCommand command(std::uint64_t seq) {
  v1::PilotCommand c;
  c.set_seq(seq);
  c.set_speed_mps(0.3);
  c.set_yaw_rate_radps(0.1);
  return c;
}

/// Allocations (in the whole process: server and client) over `count` round trips of one
/// stream, after `warm_up` of them. `last` gets the last reply.
template <class Stream>
long allocations_over(Stream& stream, int warm_up, int count, v1::GuidanceReply& last) {
  std::uint64_t seq = 0;
  const auto round_trip = [&] {
    const v1::PilotCommand c = command(++seq);
    EXPECT_TRUE(stream.Write(c));
    EXPECT_TRUE(stream.Read(&last));
    EXPECT_EQ(last.seq(), seq);
  };
  for (int i = 0; i < warm_up; ++i) round_trip();
  testing::start_counting_allocations();
  for (int i = 0; i < count; ++i) round_trip();
  return testing::stop_counting_allocations();
}

TEST(CommandCostTest, APilotCommandAllocatesNothingBeyondWhatGrpcItselfDoes) {
  planning::silence_planner_info_logs();
  session::ManualClock clock;
  session::ServerParams p;
  p.planner.max_nodes = 800;
  session::SessionManager manager(p, clock, session::ApiKeys::open());
  CoNavService service(manager);
  EchoService echo;
  int port = 0;
  grpc::ServerBuilder b;
  b.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port);
  b.RegisterService(&service);
  b.RegisterService(&echo);
  const std::unique_ptr<grpc::Server> server = b.BuildAndStart();
  ASSERT_NE(port, 0);
  const auto channel =
      grpc::CreateChannel("127.0.0.1:" + std::to_string(port), grpc::InsecureChannelCredentials());
  const auto stub = v1::CoNav::NewStub(channel);

  v1::CreateSessionRequest req;
  req.set_map_id("default");
  req.mutable_start()->set_x_m(1.0);
  req.mutable_start()->set_y_m(5.0);
  req.mutable_goal()->set_x_m(9.0);
  req.mutable_goal()->set_y_m(5.0);
  v1::CreateSessionResponse made;
  {
    grpc::ClientContext ctx;
    ASSERT_TRUE(stub->CreateSession(&ctx, req, &made).ok());
  }
  for (int i = 0; i < 600; ++i) {  // Waiting for the planner thread, not for timing.
    grpc::ClientContext ctx;
    ctx.AddMetadata("x-conav-session", made.session_id());
    ctx.AddMetadata("x-conav-token", made.token());
    v1::SessionInfo info;
    ASSERT_TRUE(stub->GetSession(&ctx, {}, &info).ok());
    if (info.state() != v1::SESSION_STATE_PLANNING) break;
    std::this_thread::sleep_for(10ms);
  }

  // A robot streams its state, so the pilot's commands are guided and drive.
  grpc::ClientContext robot_ctx;
  robot_ctx.AddMetadata("x-conav-session", made.session_id());
  robot_ctx.AddMetadata("x-conav-token", made.token());
  auto robot = stub->Robot(&robot_ctx);
  v1::RobotState state;
  state.mutable_pose()->set_x_m(1.0);
  state.mutable_pose()->set_y_m(5.0);
  v1::DriveCommand drive;
  ASSERT_TRUE(robot->Write(state));
  ASSERT_TRUE(robot->Read(&drive));

  grpc::ClientContext pilot_ctx;
  pilot_ctx.AddMetadata("x-conav-session", made.session_id());
  pilot_ctx.AddMetadata("x-conav-token", made.token());
  auto pilot = stub->Pilot(&pilot_ctx);
  v1::GuidanceReply reply;
  constexpr int kWarmUp = 200, kCommands = 2000;
  const long conav = allocations_over(*pilot, kWarmUp, kCommands, reply);
  ASSERT_FALSE(reply.planning());
  ASSERT_FALSE(reply.rejected());
  ASSERT_FALSE(reply.no_force()) << "a guided command, with a force";

  echo.like = reply;  // The echo's reply is conav's, byte for byte but the seq.
  const auto echo_stub = v1::Echo::NewStub(channel);
  grpc::ClientContext echo_ctx;
  auto echoed = echo_stub->Echo(&echo_ctx);
  v1::GuidanceReply echo_reply;
  const long baseline = allocations_over(*echoed, kWarmUp, kCommands, echo_reply);

  RecordProperty("allocations_per_command", std::to_string(double(conav) / kCommands));
  RecordProperty("echo_allocations_per_message", std::to_string(double(baseline) / kCommands));
  // gRPC's own per message vary a little from run to run (its timers, its slice buffers):
  // conav's own would add at least one per command, kCommands in all.
  EXPECT_LT(conav - baseline, kCommands / 10)
      << conav << " allocations for " << kCommands << " commands, the echo " << baseline;

  for (auto* s :
       {static_cast<grpc::ClientReaderWriter<v1::PilotCommand, v1::GuidanceReply>*>(pilot.get()),
        echoed.get()}) {
    s->WritesDone();
    EXPECT_TRUE(s->Finish().ok());
  }
  robot->WritesDone();
  robot->Finish();
  service.begin_shutdown();
  server->Shutdown(std::chrono::system_clock::now() + 2s);
}

}  // namespace
}  // namespace conav::service
