// What a pilot command costs the server beyond gRPC's own: heap allocations counted across a
// whole stream on a real gRPC server over loopback, against a bare echo service on the same
// server answering the same commands with a reply of the same size (gRPC's own allocations,
// which conav cannot remove).
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <thread>

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include "conav/v1/echo.grpc.pb.h"
#include "server/core/planning/plan_tree.h"
#include "server/recording/recorder.h"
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

/// One conav session on a real gRPC server over loopback, its robot streaming (so the pilot's
/// commands are guided and drive), and the echo service on the same server.
struct Rig {
  session::ManualClock clock;
  session::SessionManager manager;
  CoNavService service;
  EchoService echo;
  std::unique_ptr<grpc::Server> server;
  std::unique_ptr<v1::CoNav::Stub> stub;
  std::unique_ptr<v1::Echo::Stub> echo_stub;
  v1::CreateSessionResponse made;
  grpc::ClientContext robot_ctx;
  std::unique_ptr<grpc::ClientReaderWriter<v1::RobotState, v1::DriveCommand>> robot;

  static session::ServerParams params() {
    session::ServerParams p;
    p.planner.max_nodes = 800;
    return p;
  }

  explicit Rig(ServiceHooks hooks = {})
      : manager(params(), clock, session::ApiKeys::open()), service(manager, std::move(hooks)) {
    int port = 0;
    grpc::ServerBuilder b;
    b.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port);
    b.RegisterService(&service);
    b.RegisterService(&echo);
    server = b.BuildAndStart();
    EXPECT_NE(port, 0);
    const auto channel = grpc::CreateChannel("127.0.0.1:" + std::to_string(port),
                                             grpc::InsecureChannelCredentials());
    stub = v1::CoNav::NewStub(channel);
    echo_stub = v1::Echo::NewStub(channel);

    v1::CreateSessionRequest req;
    req.set_map_id("default");
    req.mutable_start()->set_x_m(1.0);
    req.mutable_start()->set_y_m(5.0);
    req.mutable_goal()->set_x_m(9.0);
    req.mutable_goal()->set_y_m(5.0);
    {
      grpc::ClientContext ctx;
      EXPECT_TRUE(stub->CreateSession(&ctx, req, &made).ok());
    }
    for (int i = 0; i < 600; ++i) {  // Waiting for the planner thread, not for timing.
      grpc::ClientContext ctx;
      credentials(ctx);
      v1::SessionInfo info;
      EXPECT_TRUE(stub->GetSession(&ctx, {}, &info).ok());
      if (info.state() != v1::SESSION_STATE_PLANNING) break;
      std::this_thread::sleep_for(10ms);
    }
    credentials(robot_ctx);
    robot = stub->Robot(&robot_ctx);
    v1::RobotState state;
    state.mutable_pose()->set_x_m(1.0);
    state.mutable_pose()->set_y_m(5.0);
    v1::DriveCommand drive;
    EXPECT_TRUE(robot->Write(state));
    EXPECT_TRUE(robot->Read(&drive));
  }

  void credentials(grpc::ClientContext& ctx) const {
    ctx.AddMetadata("x-conav-session", made.session_id());
    ctx.AddMetadata("x-conav-token", made.token());
  }

  ~Rig() {
    robot->WritesDone();
    robot->Finish();
    service.begin_shutdown();
    server->Shutdown(std::chrono::system_clock::now() + 2s);
  }
};

constexpr int kWarmUp = 200, kCommands = 2000;

/// conav's allocations over kCommands pilot commands, less the echo's over as many messages
/// on the same server; `between` runs after each of the pilot's two warm-ups, each as long
/// as the measured run.
long allocations_beyond_grpc(Rig& rig, const std::function<void()>& between = {}) {
  grpc::ClientContext pilot_ctx;
  rig.credentials(pilot_ctx);
  auto pilot = rig.stub->Pilot(&pilot_ctx);
  v1::GuidanceReply reply;
  if (between) {
    for (int i = 0; i < 2; ++i) {
      allocations_over(*pilot, 0, kWarmUp + kCommands, reply);
      between();
    }
  }
  const long conav = allocations_over(*pilot, kWarmUp, kCommands, reply);
  EXPECT_FALSE(reply.planning());
  EXPECT_FALSE(reply.rejected());
  EXPECT_FALSE(reply.no_force()) << "a guided command, with a force";

  rig.echo.like = reply;  // The echo's reply is conav's, byte for byte but the seq.
  grpc::ClientContext echo_ctx;
  auto echoed = rig.echo_stub->Echo(&echo_ctx);
  v1::GuidanceReply echo_reply;
  const long baseline = allocations_over(*echoed, kWarmUp, kCommands, echo_reply);
  for (auto* s :
       {static_cast<grpc::ClientReaderWriter<v1::PilotCommand, v1::GuidanceReply>*>(pilot.get()),
        echoed.get()}) {
    s->WritesDone();
    EXPECT_TRUE(s->Finish().ok());
  }
  ::testing::Test::RecordProperty("allocations_per_command",
                                  std::to_string(double(conav) / kCommands));
  ::testing::Test::RecordProperty("echo_allocations_per_message",
                                  std::to_string(double(baseline) / kCommands));
  std::printf("%.2f allocations a command, the echo %.2f a message\n", double(conav) / kCommands,
              double(baseline) / kCommands);
  return conav - baseline;
}

TEST(CommandCostTest, APilotCommandAllocatesNothingBeyondWhatGrpcItselfDoes) {
  planning::silence_planner_info_logs();
  Rig rig;
  // gRPC's own per message vary a little from run to run (its timers, its slice buffers):
  // conav's own would add at least one per command, kCommands in all.
  EXPECT_LT(allocations_beyond_grpc(rig), kCommands / 10);
}

TEST(CommandCostTest, ARecordedCommandAllocatesNothingEitherOnceTheQueueHasBeenAsLong) {
  planning::silence_planner_info_logs();
  const std::string dir = ::testing::TempDir() + "conav-command-cost-recording";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  session::ManualClock recorder_clock;
  recording::Recorder::Options o;
  o.dir = dir;
  o.all_sessions = true;
  // Made once the rig's manager is there; until then (the robot's first state) nothing is
  // recorded.
  std::atomic<recording::Recorder*> recorder{nullptr};
  ServiceHooks hooks;
  hooks.on_pilot_exchange = [&](const auto& s, const auto& c, const auto& g) {
    if (recording::Recorder* r = recorder.load()) r->on_pilot(s, c, g);
  };
  hooks.on_robot_exchange = [&](const auto& s, const auto& st, const auto& d) {
    if (recording::Recorder* r = recorder.load()) r->on_robot(s, st, d);
  };
  Rig rig(hooks);
  recording::Recorder recording(o, rig.manager, recorder_clock, [](const std::string&, bool) {});
  recorder = &recording;
  // Its passes run here, between the counted runs (no thread of its own to count): each
  // writes what the last run queued, and leaves both queues as long as a run.
  EXPECT_LT(allocations_beyond_grpc(rig, [&] { recording.turn(); }), kCommands / 10);
  recording.turn();
  EXPECT_EQ(recording.stats().dropped, 0u);
  // Every command and reply of the counted runs went to the file.
  EXPECT_GE(recording.stats().messages, 2u * 3 * (kWarmUp + kCommands));
  recorder = nullptr;
}

}  // namespace
}  // namespace conav::service
