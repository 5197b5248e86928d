// The service in-process on a real gRPC server (port 0) with real clients over loopback.
#include "server/service/conav_service.h"

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <thread>

#include <gmock/gmock.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include "proto/convert/reply_wire.h"
#include "server/convert/stream_wire.h"
#include "server/core/geometry/scenario.h"
#include "server/core/planning/plan_tree.h"
#include "tests/server/session/memory_store.h"

namespace conav::service {
namespace {

using session::AuthThrottle;
using ::testing::HasSubstr;
using namespace std::chrono_literals;

class ServiceTest : public ::testing::Test {
 protected:
  void SetUp() override { start(session::ApiKeys::open()); }
  /// A server with these keys (a test that wants API keys starts a second one).
  void start(session::ApiKeys keys) {
    if (server_) TearDown();
    planning::silence_planner_info_logs();
    session::ServerParams p;
    p.planner.max_nodes = 800;
    p.planner_threads = 1;
    p.pilot_timeout_s = 0.2;
    p.session_idle_ttl_s = 60.0;
    p.max_watchers_per_session = 2;
    manager_ = std::make_unique<session::SessionManager>(p, clock_, std::move(keys));
    service_ = std::make_unique<CoNavService>(*manager_, hooks_);
    grpc::ServerBuilder b;
    b.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port_);
    b.RegisterService(service_.get());
    server_ = b.BuildAndStart();
    ASSERT_NE(port_, 0);
    channel_ = grpc::CreateChannel("127.0.0.1:" + std::to_string(port_),
                                   grpc::InsecureChannelCredentials());
    stub_ = v1::CoNav::NewStub(channel_);
  }
  void TearDown() override {
    service_->begin_shutdown();
    server_->Shutdown(std::chrono::system_clock::now() + 2s);
  }

  v1::CreateSessionResponse create(
      double start_y = 5.0, std::uint32_t nodes = 800, grpc::Status* status = nullptr,
      const std::string& key = "",
      const std::function<void(v1::CreateSessionRequest&)>& adjust = nullptr) {
    v1::CreateSessionRequest req;
    req.set_map_id("default");
    req.mutable_start()->set_x_m(1.0);
    req.mutable_start()->set_y_m(start_y);
    req.mutable_goal()->set_x_m(9.0);
    req.mutable_goal()->set_y_m(5.0);
    req.mutable_planner()->set_max_nodes(nodes);
    if (adjust) adjust(req);
    grpc::ClientContext ctx;
    if (!key.empty()) ctx.AddMetadata("x-conav-api-key", key);
    v1::CreateSessionResponse resp;
    const grpc::Status s = stub_->CreateSession(&ctx, req, &resp);
    if (status) *status = s;
    made_[resp.session_id()] = resp;
    return resp;
  }

  v1::SessionInfo wait_ready(const std::string& id) {
    // Bounded generously: under stress-ng the planner thread shares the cores with everything
    // (6 s was seen to run out); the test waits on the planner, it does not time it.
    const auto give_up = std::chrono::steady_clock::now() + 60s;
    while (std::chrono::steady_clock::now() < give_up) {
      grpc::ClientContext ctx;
      watch(&ctx, made_.at(id));
      v1::GetSessionRequest req;
      v1::SessionInfo info;
      EXPECT_TRUE(stub_->GetSession(&ctx, req, &info).ok());
      if (info.state() != v1::SESSION_STATE_PLANNING) return info;
      std::this_thread::sleep_for(10ms);  // Waiting for the planner thread, not for timing.
    }
    ADD_FAILURE() << "still planning";
    return {};
  }

  /// GetSession on `session_id` with a wrong token: UNAUTHENTICATED, and how long it took.
  std::chrono::steady_clock::duration wrong_token_call(const std::string& session_id) {
    grpc::ClientContext ctx;
    ctx.AddMetadata("x-conav-session", session_id);
    ctx.AddMetadata("x-conav-token", "a-guess");
    v1::SessionInfo info;
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_EQ(stub_->GetSession(&ctx, {}, &info).error_code(), grpc::StatusCode::UNAUTHENTICATED);
    return std::chrono::steady_clock::now() - t0;
  }

  static void authorize(grpc::ClientContext* ctx, const v1::CreateSessionResponse& s) {
    ctx->AddMetadata("x-conav-session", s.session_id());
    ctx->AddMetadata("x-conav-token", s.token());
  }
  /// With the read-only watch token.
  static void watch(grpc::ClientContext* ctx, const v1::CreateSessionResponse& s) {
    ctx->AddMetadata("x-conav-session", s.session_id());
    ctx->AddMetadata("x-conav-token", s.watch_token());
  }

  /// A new pilot stream's commands drive once it has run pilot_timeout_s (200 ms here, the
  /// backlog of its opening read by then): the clock past it, and the command sent again.
  template <class Stream>
  void past_learning(Stream& pilot, v1::PilotCommand c) {
    clock_.advance(std::chrono::milliseconds(200));
    c.set_seq(c.seq() + 1);
    v1::GuidanceReply r;
    ASSERT_TRUE(pilot.Write(c));
    ASSERT_TRUE(pilot.Read(&r));
  }

  static v1::PilotCommand command(std::uint64_t seq, double vx, double vy) {
    v1::PilotCommand c;
    c.set_seq(seq);
    c.mutable_velocity_mps()->set_x(vx);
    c.mutable_velocity_mps()->set_y(vy);
    return c;
  }

  session::ManualClock clock_;
  ServiceHooks hooks_;  ///< The next start()'s.
  std::unique_ptr<session::SessionManager> manager_;
  std::unique_ptr<CoNavService> service_;
  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::CoNav::Stub> stub_;
  std::map<std::string, v1::CreateSessionResponse> made_;
};

TEST_F(ServiceTest, EveryCommandGetsOneReplyInOrder) {
  const auto s = create();
  ASSERT_EQ(wait_ready(s.session_id()).state(), v1::SESSION_STATE_READY);
  grpc::ClientContext ctx;
  authorize(&ctx, s);
  auto stream = stub_->Pilot(&ctx);
  for (std::uint64_t i = 1; i <= 300; ++i) {
    ASSERT_TRUE(stream->Write(command(i, 0.3, 0.0)));
    v1::GuidanceReply r;
    ASSERT_TRUE(stream->Read(&r));
    ASSERT_EQ(r.seq(), i);
    ASSERT_FALSE(r.planning());
    ASSERT_FALSE(r.rejected());
  }
  stream->WritesDone();
  EXPECT_TRUE(stream->Finish().ok());
}

TEST_F(ServiceTest, PipelinedCommandsAreAnsweredInOrderToo) {
  const auto s = create();
  wait_ready(s.session_id());
  grpc::ClientContext ctx;
  authorize(&ctx, s);
  auto stream = stub_->Pilot(&ctx);
  std::thread writer([&] {
    for (std::uint64_t i = 1; i <= 500; ++i) stream->Write(command(i, 0.2, 0.1));
    stream->WritesDone();
  });
  std::uint64_t expected = 1;
  for (v1::GuidanceReply r; stream->Read(&r); ++expected) ASSERT_EQ(r.seq(), expected);
  writer.join();
  EXPECT_EQ(expected, 501u);
  EXPECT_TRUE(stream->Finish().ok());
}

TEST_F(ServiceTest, ZeroCommandZeroForceAndTheForceIsTheCores) {
  const auto s = create();
  wait_ready(s.session_id());
  // What the core computes for the same first step, on the same shared tree.
  const auto session = manager_->find(s.session_id());
  guidance::Guidance local(session::ServerParams{}.guidance, session->tree(),
                           session->scenario().goal, 64, session->tree()->start_node());
  std::vector<guidance::MovingCircle> obstacles;
  for (const auto& c : session->scenario().map.obstacles)
    obstacles.push_back({c.center, c.radius_m, {0, 0}});
  const guidance::GuidanceOutput expected =
      local.step({session->scenario().start.position(), 0.0, {0.25, -0.1}}, obstacles);

  grpc::ClientContext ctx;
  authorize(&ctx, s);
  auto stream = stub_->Pilot(&ctx);
  v1::GuidanceReply r;
  ASSERT_TRUE(stream->Write(command(1, 0.25, -0.1)));
  ASSERT_TRUE(stream->Read(&r));
  EXPECT_DOUBLE_EQ(r.force_n().x(), expected.force_n.x());
  EXPECT_DOUBLE_EQ(r.force_n().y(), expected.force_n.y());
  EXPECT_DOUBLE_EQ(r.u_cbf_mps().x(), expected.u_cbf_mps.x());
  EXPECT_DOUBLE_EQ(r.force_linear_n(), expected.haptic.linear_n);
  EXPECT_EQ(r.path_id(), expected.path_id);
  ASSERT_TRUE(stream->Write(command(2, 0.0, 0.0)));
  ASSERT_TRUE(stream->Read(&r));
  EXPECT_TRUE(r.zero_command());
  EXPECT_EQ(r.force_n().x(), 0.0);
  EXPECT_EQ(r.force_n().y(), 0.0);
  stream->WritesDone();
  EXPECT_TRUE(stream->Finish().ok());
}

TEST_F(ServiceTest, PlanningSessionsAnswerZeroForceWithThePlanningFlag) {
  const auto s = create(5.0, 20000);  // Takes seconds on this machine.
  grpc::ClientContext ctx;
  authorize(&ctx, s);
  auto stream = stub_->Pilot(&ctx);
  v1::GuidanceReply r;
  ASSERT_TRUE(stream->Write(command(1, 0.3, 0.0)));
  ASSERT_TRUE(stream->Read(&r));
  EXPECT_TRUE(r.planning());
  EXPECT_EQ(r.force_n().x(), 0.0);
  grpc::ClientContext tree_ctx;
  watch(&tree_ctx, s);
  v1::GetTreeRequest req;
  req.set_session_id(s.session_id());
  v1::TreeResponse tree;
  EXPECT_EQ(stub_->GetTree(&tree_ctx, req, &tree).error_code(),
            grpc::StatusCode::FAILED_PRECONDITION);
  ctx.TryCancel();
}

TEST_F(ServiceTest, PlanningDoesNotHoldUpOtherSessions) {
  const auto ready = create(5.0);
  wait_ready(ready.session_id());
  const auto big = create(3.0, 20000);  // Now planning on the pool.
  grpc::ClientContext ctx;
  authorize(&ctx, ready);
  auto stream = stub_->Pilot(&ctx);
  for (std::uint64_t i = 1; i <= 200; ++i) {
    ASSERT_TRUE(stream->Write(command(i, 0.3, 0.0)));
    v1::GuidanceReply r;
    ASSERT_TRUE(stream->Read(&r));
    ASSERT_FALSE(r.planning()) << "the ready session kept its guidance";
  }
  EXPECT_EQ(manager_->find(big.session_id())->info().state, session::SessionState::kPlanning)
      << "200 guidance replies came back while the other tree was still growing";
  stream->WritesDone();
  EXPECT_TRUE(stream->Finish().ok());
}

TEST_F(ServiceTest, SessionsWithTheSameMapGoalAndParamsShareOneTree) {
  const auto a = create(5.0);
  const auto b = create(4.0);  // Another start: the same tree serves it.
  const auto ia = wait_ready(a.session_id());
  const auto ib = wait_ready(b.session_id());
  EXPECT_EQ(ib.state(), v1::SESSION_STATE_READY);
  EXPECT_TRUE(ib.shared_tree());
  EXPECT_EQ(manager_->find(a.session_id())->tree(), manager_->find(b.session_id())->tree());
  EXPECT_EQ(manager_->usage().trees.trees, 1u);
  EXPECT_EQ(ia.tree_nodes(), ib.tree_nodes());
  // A third, asking once the tree is ready, gets it at once, marked shared.
  const auto c = create(4.5);
  EXPECT_EQ(c.info().state(), v1::SESSION_STATE_READY);
  EXPECT_TRUE(c.info().shared_tree());
  EXPECT_FALSE(ia.shared_tree()) << "the first planned it";
  create(5.0, 900);  // Other parameters: another tree (being planned, or ready).
  const auto held = manager_->usage().trees;
  EXPECT_EQ(held.trees + held.planning, 2u);
}

TEST_F(ServiceTest, BadRequestsGetTheRightStatusAndAMessage) {
  grpc::Status st;
  v1::CreateSessionRequest req;
  req.set_map_id("atlantis");
  {
    grpc::ClientContext ctx;
    v1::CreateSessionResponse resp;
    st = stub_->CreateSession(&ctx, req, &resp);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::NOT_FOUND);
    EXPECT_THAT(st.error_message(), HasSubstr("atlantis"));
  }
  create(5.2, 800, &st);  // Start fine; now one inside obstacle 0.
  EXPECT_TRUE(st.ok());
  {
    v1::CreateSessionRequest bad;
    bad.set_map_id("default");
    bad.mutable_start()->set_x_m(3.0);
    bad.mutable_start()->set_y_m(5.2);
    bad.mutable_goal()->set_x_m(9.0);
    bad.mutable_goal()->set_y_m(5.0);
    grpc::ClientContext ctx;
    v1::CreateSessionResponse resp;
    st = stub_->CreateSession(&ctx, bad, &resp);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_THAT(st.error_message(), HasSubstr("start pose"));
    bad.mutable_start()->set_x_m(NAN);
    grpc::ClientContext ctx2;
    EXPECT_EQ(stub_->CreateSession(&ctx2, bad, &resp).error_code(),
              grpc::StatusCode::INVALID_ARGUMENT);
    bad.mutable_start()->set_x_m(1.0);
    bad.mutable_planner()->set_max_nodes(1);
    grpc::ClientContext ctx3;
    st = stub_->CreateSession(&ctx3, bad, &resp);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_THAT(st.error_message(), HasSubstr("max_nodes"));
  }
  {
    v1::UploadMapRequest up;
    up.mutable_map()->set_x_max_m(-1);  // Inverted bounds.
    grpc::ClientContext ctx;
    v1::MapInfo info;
    st = stub_->UploadMap(&ctx, up, &info);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_THAT(st.error_message(), HasSubstr("bounds"));
  }
  {
    v1::GetSessionRequest g;
    g.set_session_id("nope");
    grpc::ClientContext ctx;
    ctx.AddMetadata("x-conav-session", "nope");
    ctx.AddMetadata("x-conav-token", "whatever");
    v1::SessionInfo info;
    EXPECT_EQ(stub_->GetSession(&ctx, g, &info).error_code(), grpc::StatusCode::NOT_FOUND);
  }
}

TEST_F(ServiceTest, StreamsNeedTheRightToken) {
  const auto s = create();
  {
    grpc::ClientContext ctx;
    ctx.AddMetadata("x-conav-session", s.session_id());
    ctx.AddMetadata("x-conav-token", "not-the-token");
    auto stream = stub_->Pilot(&ctx);
    v1::GuidanceReply r;
    EXPECT_FALSE(stream->Read(&r));
    const grpc::Status st = stream->Finish();
    EXPECT_EQ(st.error_code(), grpc::StatusCode::UNAUTHENTICATED);
    EXPECT_THAT(st.error_message(), HasSubstr("x-conav-token"));
  }
  {
    grpc::ClientContext ctx;
    ctx.AddMetadata("x-conav-session", "s999-ffff");
    ctx.AddMetadata("x-conav-token", s.token());
    auto stream = stub_->Robot(&ctx);
    v1::DriveCommand d;
    EXPECT_FALSE(stream->Read(&d));
    EXPECT_EQ(stream->Finish().error_code(), grpc::StatusCode::NOT_FOUND);
  }
  {
    grpc::ClientContext ctx;
    ctx.AddMetadata("x-conav-session", s.session_id());
    v1::CloseSessionResponse resp;
    EXPECT_EQ(stub_->CloseSession(&ctx, {}, &resp).error_code(), grpc::StatusCode::UNAUTHENTICATED);
  }
}

TEST_F(ServiceTest, ASecondPilotStreamIsRefused) {
  const auto s = create();
  wait_ready(s.session_id());
  grpc::ClientContext first_ctx;
  authorize(&first_ctx, s);
  auto first = stub_->Pilot(&first_ctx);
  v1::GuidanceReply r;
  ASSERT_TRUE(first->Write(command(1, 0.1, 0)));
  ASSERT_TRUE(first->Read(&r));
  grpc::ClientContext second_ctx;
  authorize(&second_ctx, s);
  auto second = stub_->Pilot(&second_ctx);
  EXPECT_FALSE(second->Read(&r));
  const grpc::Status st = second->Finish();
  EXPECT_EQ(st.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_THAT(st.error_message(), HasSubstr("pilot stream already"));
  // The first is unharmed.
  ASSERT_TRUE(first->Write(command(2, 0.1, 0)));
  ASSERT_TRUE(first->Read(&r));
  EXPECT_EQ(r.seq(), 2u);
  first->WritesDone();
  EXPECT_TRUE(first->Finish().ok());
}

TEST_F(ServiceTest, MalformedCommandsAreRejectedAndTheStreamStaysOpen) {
  const auto s = create();
  wait_ready(s.session_id());
  grpc::ClientContext ctx;
  authorize(&ctx, s);
  auto stream = stub_->Pilot(&ctx);
  v1::GuidanceReply r;
  for (const v1::PilotCommand& bad :
       {command(1, NAN, 0), command(2, INFINITY, 0), command(3, 50.0, 0)}) {
    ASSERT_TRUE(stream->Write(bad));
    ASSERT_TRUE(stream->Read(&r));
    EXPECT_TRUE(r.rejected());
    EXPECT_FALSE(r.reject_reason().empty());
    EXPECT_EQ(r.force_n().x(), 0.0);
  }
  v1::PilotCommand spin;
  spin.set_seq(4);
  spin.set_yaw_rate_radps(-1e9);
  ASSERT_TRUE(stream->Write(spin));
  ASSERT_TRUE(stream->Read(&r));
  EXPECT_THAT(r.reject_reason(), HasSubstr("yaw_rate_radps"));
  ASSERT_TRUE(stream->Write(command(5, 0.3, 0)));
  ASSERT_TRUE(stream->Read(&r));
  EXPECT_FALSE(r.rejected());
  stream->WritesDone();
  EXPECT_TRUE(stream->Finish().ok());
}

TEST_F(ServiceTest, ADroppedClientCostsTheOthersNothing) {
  const auto a = create(5.0);
  const auto b = create(4.0);
  wait_ready(a.session_id());
  wait_ready(b.session_id());
  {
    auto ctx = std::make_unique<grpc::ClientContext>();
    authorize(ctx.get(), a);
    auto stream = stub_->Pilot(ctx.get());
    v1::GuidanceReply r;
    ASSERT_TRUE(stream->Write(command(1, 0.2, 0)));
    ASSERT_TRUE(stream->Read(&r));
    ctx->TryCancel();  // Vanishes mid-stream.
    stream->Finish();
  }
  grpc::ClientContext ctx;
  authorize(&ctx, b);
  auto stream = stub_->Pilot(&ctx);
  v1::GuidanceReply r;
  ASSERT_TRUE(stream->Write(command(1, 0.2, 0)));
  ASSERT_TRUE(stream->Read(&r));
  EXPECT_FALSE(r.rejected());
  // The dropped session takes a new pilot stream once the server has seen the drop.
  for (int i = 0; i < 200 && manager_->find(a.session_id())->info().pilot_connected; ++i) {
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_FALSE(manager_->find(a.session_id())->info().pilot_connected);
  grpc::ClientContext again_ctx;
  authorize(&again_ctx, a);
  auto again = stub_->Pilot(&again_ctx);
  ASSERT_TRUE(again->Write(command(9, 0.2, 0)));
  ASSERT_TRUE(again->Read(&r));
  EXPECT_EQ(r.seq(), 9u);
  again->WritesDone();
  again->Finish();
  stream->WritesDone();
  stream->Finish();
}

TEST_F(ServiceTest, TheRobotGetsThePilotsCommandUntilThePilotGoesSilent) {
  const auto s = create();
  wait_ready(s.session_id());
  grpc::ClientContext pctx, rctx;
  authorize(&pctx, s);
  authorize(&rctx, s);
  auto pilot = stub_->Pilot(&pctx);
  auto robot = stub_->Robot(&rctx);
  v1::GuidanceReply reply;
  ASSERT_TRUE(pilot->Write(command(1, 0.4, 0.0)));
  ASSERT_TRUE(pilot->Read(&reply));
  past_learning(*pilot, command(1, 0.4, 0.0));
  v1::RobotState state;
  state.set_seq(7);
  state.mutable_pose()->set_x_m(1.0);
  state.mutable_pose()->set_y_m(5.0);
  v1::DriveCommand drive;
  ASSERT_TRUE(robot->Write(state));
  ASSERT_TRUE(robot->Read(&drive));
  EXPECT_EQ(drive.seq(), 7u);
  EXPECT_FALSE(drive.pilot_stale());
  EXPECT_DOUBLE_EQ(drive.velocity_mps().x(), 0.4);
  EXPECT_DOUBLE_EQ(drive.speed_mps(), 0.4);  // Heading 0: all of it forward.
  clock_.advance(250ms);                     // Past the 200 ms pilot timeout.
  ASSERT_TRUE(robot->Write(state));
  ASSERT_TRUE(robot->Read(&drive));
  EXPECT_TRUE(drive.pilot_stale());
  EXPECT_EQ(drive.speed_mps(), 0.0);
  EXPECT_EQ(drive.yaw_rate_radps(), 0.0);
  state.mutable_pose()->set_theta_rad(NAN);
  ASSERT_TRUE(robot->Write(state));
  ASSERT_TRUE(robot->Read(&drive));
  EXPECT_TRUE(drive.rejected());
  EXPECT_EQ(drive.speed_mps(), 0.0);
  pilot->WritesDone();
  pilot->Finish();
  robot->WritesDone();
  robot->Finish();
}

TEST_F(ServiceTest, WatchersSeeSnapshotsAndObstacleUpdates) {
  const auto s = create();
  wait_ready(s.session_id());
  {
    v1::UpdateObstaclesRequest up;
    v1::DynamicObstacle* o = up.add_obstacles();
    o->set_id(3);
    o->mutable_circle()->set_x_m(5.0);
    o->mutable_circle()->set_y_m(6.0);
    o->mutable_circle()->set_radius_m(0.3);
    o->mutable_velocity_mps()->set_x(0.5);
    grpc::ClientContext ctx;
    authorize(&ctx, s);
    v1::UpdateObstaclesResponse resp;
    ASSERT_TRUE(stub_->UpdateObstacles(&ctx, up, &resp).ok());
    EXPECT_EQ(resp.count(), 1u);
    o->mutable_circle()->set_radius_m(NAN);
    grpc::ClientContext bad_ctx;
    authorize(&bad_ctx, s);
    EXPECT_EQ(stub_->UpdateObstacles(&bad_ctx, up, &resp).error_code(),
              grpc::StatusCode::INVALID_ARGUMENT);
    // The laser's set: one on open floor, one that is the map's first obstacle.
    v1::UpdateObstaclesRequest sensed;
    sensed.set_sensed(true);
    v1::DynamicObstacle* free_one = sensed.add_obstacles();
    free_one->set_id(1);
    free_one->mutable_circle()->set_x_m(1.0);
    free_one->mutable_circle()->set_y_m(8.5);
    free_one->mutable_circle()->set_radius_m(0.3);
    v1::DynamicObstacle* map_one = sensed.add_obstacles();
    map_one->set_id(2);
    map_one->mutable_circle()->set_x_m(3.0);
    map_one->mutable_circle()->set_y_m(5.2);
    map_one->mutable_circle()->set_radius_m(0.7);
    grpc::ClientContext sensed_ctx;
    authorize(&sensed_ctx, s);
    ASSERT_TRUE(stub_->UpdateObstacles(&sensed_ctx, sensed, &resp).ok());
    EXPECT_EQ(resp.count(), 1u);
    EXPECT_EQ(resp.dropped_as_map(), 1u);
  }
  grpc::ClientContext ctx;
  watch(&ctx, s);
  v1::WatchRequest req;
  req.set_session_id(s.session_id());
  req.set_rate_hz(50);
  auto reader = stub_->Watch(&ctx, req);
  v1::SessionSnapshot snap;
  ASSERT_TRUE(reader->Read(&snap));
  EXPECT_GT(snap.path_size(), 10);
  EXPECT_DOUBLE_EQ(snap.path(0).x_m(), 1.0);                     // From the start...
  EXPECT_DOUBLE_EQ(snap.path(snap.path_size() - 1).x_m(), 9.0);  // ...to the goal.
  for (int i = 0; i < 2; ++i) ASSERT_TRUE(reader->Read(&snap));
  EXPECT_EQ(snap.info().session_id(), s.session_id());
  EXPECT_EQ(snap.info().state(), v1::SESSION_STATE_READY);
  EXPECT_EQ(snap.path_size(), 0) << "the path comes once, in the first snapshot";
  ASSERT_EQ(snap.obstacles_size(), 1) << "the sensed update left the given ones alone";
  EXPECT_EQ(snap.obstacles(0).id(), 3u);
  ASSERT_EQ(snap.sensed_obstacles_size(), 1);  // The manual clock: it has not expired.
  EXPECT_EQ(snap.sensed_obstacles(0).id(), 1u);
  EXPECT_EQ(manager_->find(s.session_id())->info().watchers, 1u);
  ctx.TryCancel();
  EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::CANCELLED);
}

TEST_F(ServiceTest, ASensedSetsScanGoesToTheHookAndABadOneLosesNothing) {
  std::vector<v1::LaserScan> shown;
  hooks_.on_scan = [&](const session::Session&, const v1::LaserScan& scan) {
    shown.push_back(scan);
  };
  start(session::ApiKeys::open());
  const auto s = create();
  wait_ready(s.session_id());
  v1::UpdateObstaclesRequest up;
  up.set_sensed(true);
  v1::DynamicObstacle* o = up.add_obstacles();
  o->set_id(1);
  o->mutable_circle()->set_x_m(1.0);
  o->mutable_circle()->set_y_m(8.5);
  o->mutable_circle()->set_radius_m(0.3);
  v1::LaserScan* scan = up.mutable_scan();
  scan->set_stamp_s(1.7e9);
  scan->mutable_laser_pose()->set_x_m(1.0);
  scan->mutable_laser_pose()->set_y_m(5.0);
  scan->set_angle_min_rad(-1.5);
  scan->set_angle_increment_rad(0.01);
  scan->set_range_min_m(0.1);
  scan->set_range_max_m(8.0);
  for (int i = 0; i < 301; ++i) scan->add_ranges_m(3.5f);
  const auto update = [&](const v1::UpdateObstaclesRequest& req) {
    grpc::ClientContext ctx;
    authorize(&ctx, s);
    v1::UpdateObstaclesResponse resp;
    return stub_->UpdateObstacles(&ctx, req, &resp);
  };
  ASSERT_TRUE(update(up).ok());
  ASSERT_EQ(shown.size(), 1u);
  EXPECT_EQ(shown[0].ranges_m_size(), 301);
  EXPECT_EQ(shown[0].laser_pose().y_m(), 5.0);
  // A bad scan: the whole update is refused, by the scan's field; the sensed set stays.
  v1::UpdateObstaclesRequest bad = up;
  bad.mutable_obstacles(0)->mutable_circle()->set_x_m(2.0);
  bad.mutable_scan()->set_range_max_m(std::numeric_limits<double>::infinity());
  const grpc::Status refused = update(bad);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(refused.error_message(), HasSubstr("scan.range_max_m"));
  // A scan without a sensed set is not one.
  v1::UpdateObstaclesRequest given = up;
  given.set_sensed(false);
  EXPECT_EQ(update(given).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(shown.size(), 1u) << "nothing refused reached the hook";
  const session::Snapshot snap = manager_->find(s.session_id())->snapshot();
  ASSERT_EQ(snap.sensed.size(), 1u);
  EXPECT_EQ(snap.sensed[0].second.center.x(), 1.0) << "the refused update left it";
  EXPECT_TRUE(snap.obstacles.empty());
}

TEST_F(ServiceTest, TheCameraStreamLeavesOnlyItsLatestFrameForWatchersAndRefusesBadOnes) {
  std::mutex m;
  std::condition_variable cv;
  std::vector<std::uint64_t> kept;  // What the server took, in order (its hook).
  hooks_.on_camera = [&](const session::Session&, const v1::CameraFrame& f) {
    const std::lock_guard lock(m);
    kept.push_back(f.seq());
    cv.notify_all();
  };
  const auto wait_kept = [&](std::size_t n) {
    std::unique_lock lock(m);
    return cv.wait_for(lock, 10s, [&] { return kept.size() >= n; });
  };
  start(session::ApiKeys::open());
  const auto s = create();

  const auto frame = [](std::uint64_t seq) {
    v1::CameraFrame f;
    f.set_seq(seq);
    f.set_image_stamp_s(1.7e9 + static_cast<double>(seq));
    f.set_sent_s(1.7e9 + static_cast<double>(seq));
    f.set_format("jpeg");
    f.set_data(std::string(100 + seq, '\xff'));
    return f;
  };
  {
    grpc::ClientContext cctx;
    authorize(&cctx, s);
    v1::CameraSummary summary;
    cctx.set_deadline(std::chrono::system_clock::now() + 20s);
    auto camera = stub_->Camera(&cctx, &summary);
    for (std::uint64_t i = 1; i <= 3; ++i) {
      if (i > 1) clock_.advance(50ms);  // 20 a second: under the 30 a second kept.
      ASSERT_TRUE(camera->Write(frame(i)));
      ASSERT_TRUE(wait_kept(i));
    }
    // A watcher (the read-only token) that comes now gets the latest only: frame 3.
    grpc::ClientContext wctx;
    watch(&wctx, s);
    wctx.set_deadline(std::chrono::system_clock::now() + 20s);  // A bug fails, never hangs.
    auto reader = stub_->WatchCamera(&wctx, v1::WatchCameraRequest());
    v1::CameraFrame got;
    ASSERT_TRUE(reader->Read(&got));
    EXPECT_EQ(got.seq(), 3u) << "never a backlog: the newest frame";
    EXPECT_EQ(got.data().size(), 103u);
    EXPECT_GT(got.received_s(), 1.7e9) << "stamped by the server";
    // 0 ms after frame 3 by the clock: dropped, and counted when the stream ends.
    ASSERT_TRUE(camera->Write(frame(4)));
    camera->WritesDone();
    ASSERT_TRUE(camera->Finish().ok());
    EXPECT_EQ(summary.accepted(), 3u);
    EXPECT_EQ(summary.dropped_too_fast(), 1u);
    // The next camera stream's frame reaches the same watcher.
    clock_.advance(50ms);
    grpc::ClientContext c2;
    authorize(&c2, s);
    c2.set_deadline(std::chrono::system_clock::now() + 20s);
    v1::CameraSummary summary2;
    auto camera2 = stub_->Camera(&c2, &summary2);
    ASSERT_TRUE(camera2->Write(frame(5)));
    ASSERT_TRUE(reader->Read(&got));
    EXPECT_EQ(got.seq(), 5u);
    // A frame without data ends the stream, saying why.
    clock_.advance(50ms);
    v1::CameraFrame empty = frame(6);
    empty.clear_data();
    (void)camera2->Write(empty);
    const grpc::Status refused = camera2->Finish();
    EXPECT_EQ(refused.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_THAT(refused.error_message(), HasSubstr("camera frame data"));
    wctx.TryCancel();
    (void)reader->Finish();
  }
  // The watch token may not send frames.
  grpc::ClientContext bad;
  watch(&bad, s);
  v1::CameraSummary none;
  auto w = stub_->Camera(&bad, &none);
  (void)w->Write(frame(9));
  EXPECT_EQ(w->Finish().error_code(), grpc::StatusCode::PERMISSION_DENIED);
  const std::lock_guard lock(m);
  EXPECT_EQ(kept, (std::vector<std::uint64_t>{1, 2, 3, 5}));
}

TEST_F(ServiceTest, ShutdownStopsRobotsFirstThenEndsStreamsUnavailable) {
  const auto s = create();
  wait_ready(s.session_id());
  grpc::ClientContext pctx, rctx;
  authorize(&pctx, s);
  authorize(&rctx, s);
  auto pilot = stub_->Pilot(&pctx);
  auto robot = stub_->Robot(&rctx);
  v1::GuidanceReply reply;
  ASSERT_TRUE(pilot->Write(command(1, 0.5, 0.0)));
  ASSERT_TRUE(pilot->Read(&reply));
  past_learning(*pilot, command(1, 0.5, 0.0));
  v1::RobotState state;
  state.mutable_pose()->set_x_m(1.0);
  state.mutable_pose()->set_y_m(5.0);
  v1::DriveCommand drive;
  ASSERT_TRUE(robot->Write(state));
  ASSERT_TRUE(robot->Read(&drive));
  ASSERT_GT(drive.speed_mps(), 0.0);
  service_->begin_shutdown();
  ASSERT_TRUE(robot->Read(&drive)) << "a last command before the end";
  EXPECT_EQ(drive.speed_mps(), 0.0);
  EXPECT_EQ(drive.yaw_rate_radps(), 0.0);
  EXPECT_FALSE(robot->Read(&drive));
  EXPECT_EQ(robot->Finish().error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_FALSE(pilot->Read(&reply));
  EXPECT_EQ(pilot->Finish().error_code(), grpc::StatusCode::UNAVAILABLE);
  grpc::Status st;
  create(5.0, 800, &st);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::UNAVAILABLE);
}

TEST_F(ServiceTest, AWatchTokenObservesButNeverDrives) {
  const auto s = create();
  wait_ready(s.session_id());
  {
    grpc::ClientContext ctx;
    watch(&ctx, s);
    auto stream = stub_->Pilot(&ctx);
    v1::GuidanceReply r;
    EXPECT_FALSE(stream->Read(&r));
    EXPECT_EQ(stream->Finish().error_code(), grpc::StatusCode::PERMISSION_DENIED);
  }
  {
    grpc::ClientContext ctx;
    watch(&ctx, s);
    v1::UpdateObstaclesResponse resp;
    EXPECT_EQ(stub_->UpdateObstacles(&ctx, {}, &resp).error_code(),
              grpc::StatusCode::PERMISSION_DENIED);
  }
  {
    grpc::ClientContext ctx;
    watch(&ctx, s);
    v1::GetTreeRequest req;
    v1::TreeResponse tree;
    ASSERT_TRUE(stub_->GetTree(&ctx, req, &tree).ok());
    EXPECT_FALSE(tree.nodes(0).has_parent());
  }
  {  // A body that names another session than the metadata.
    const auto other = create(5.5);
    grpc::ClientContext ctx;
    authorize(&ctx, s);
    v1::GetSessionRequest req;
    req.set_session_id(other.session_id());
    v1::SessionInfo info;
    const grpc::Status st = stub_->GetSession(&ctx, req, &info);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_THAT(st.error_message(), HasSubstr("x-conav-session says"));
  }
  {  // Its own map, with its token; no other.
    grpc::ClientContext ctx;
    watch(&ctx, s);
    v1::GetMapRequest req;
    req.set_map_id("default");
    v1::MapInfo map;
    ASSERT_TRUE(stub_->GetMap(&ctx, req, &map).ok());
    EXPECT_GT(map.map().obstacles_size(), 0);
    grpc::ClientContext other_ctx;
    watch(&other_ctx, s);
    req.set_map_id("trap");
    EXPECT_EQ(stub_->GetMap(&other_ctx, req, &map).error_code(),
              grpc::StatusCode::PERMISSION_DENIED);
  }
}

TEST_F(ServiceTest, ApiKeysDecideServerWideCallsAndWhoSeesWhat) {
  start(
      session::ApiKeys::parse("root admin rrrrrrrrrrrrrrrrrrrr\n"
                              "ann operator aaaaaaaaaaaaaaaaaaaa\n"
                              "bob operator bbbbbbbbbbbbbbbbbbbb\n",
                              "keys"));
  const std::string ann = "aaaaaaaaaaaaaaaaaaaa", bob = "bbbbbbbbbbbbbbbbbbbb",
                    root = "rrrrrrrrrrrrrrrrrrrr";
  grpc::Status st;
  create(5.0, 800, &st);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  create(5.0, 800, &st, "wrong-wrong-wrong-wrong");
  EXPECT_EQ(st.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  const auto s = create(5.0, 800, &st, ann);
  ASSERT_TRUE(st.ok()) << st.error_message();
  const auto count_as = [&](const std::string& key) {
    grpc::ClientContext ctx;
    ctx.AddMetadata("x-conav-api-key", key);
    v1::ListSessionsResponse resp;
    EXPECT_TRUE(stub_->ListSessions(&ctx, {}, &resp).ok());
    return resp.sessions_size();
  };
  EXPECT_EQ(count_as(ann), 1);
  EXPECT_EQ(count_as(bob), 0);
  EXPECT_EQ(count_as(root), 1);
  const auto get_as = [&](const std::string& key) {
    grpc::ClientContext ctx;
    ctx.AddMetadata("x-conav-session", s.session_id());
    ctx.AddMetadata("x-conav-api-key", key);
    v1::SessionInfo info;
    return stub_->GetSession(&ctx, {}, &info).error_code();
  };
  EXPECT_EQ(get_as(ann), grpc::StatusCode::OK);
  EXPECT_EQ(get_as(root), grpc::StatusCode::OK);
  EXPECT_EQ(get_as(bob), grpc::StatusCode::PERMISSION_DENIED);
  // Maps belong to their uploader.
  v1::UploadMapRequest up;
  up.mutable_map()->set_x_max_m(10);
  up.mutable_map()->set_y_max_m(10);
  v1::MapInfo uploaded;
  {
    grpc::ClientContext ctx;
    ctx.AddMetadata("x-conav-api-key", bob);
    ASSERT_TRUE(stub_->UploadMap(&ctx, up, &uploaded).ok());
  }
  const auto maps_of = [&](const std::string& key) {
    grpc::ClientContext ctx;
    ctx.AddMetadata("x-conav-api-key", key);
    v1::ListMapsResponse resp;
    EXPECT_TRUE(stub_->ListMaps(&ctx, {}, &resp).ok());
    return resp.maps_size();
  };
  EXPECT_EQ(maps_of(bob), 3);  // The two built-ins and its own.
  EXPECT_EQ(maps_of(ann), 2);
  v1::DeleteMapRequest del;
  del.set_map_id(uploaded.map_id());
  v1::DeleteMapResponse deleted;
  {
    grpc::ClientContext ctx;
    ctx.AddMetadata("x-conav-api-key", ann);
    EXPECT_EQ(stub_->DeleteMap(&ctx, del, &deleted).error_code(),
              grpc::StatusCode::PERMISSION_DENIED);
  }
  {
    grpc::ClientContext ctx;
    ctx.AddMetadata("x-conav-api-key", bob);
    EXPECT_TRUE(stub_->DeleteMap(&ctx, del, &deleted).ok());
  }
  EXPECT_EQ(maps_of(bob), 2);
  // An admin closes another's session; the owner could have too.
  grpc::ClientContext close_ctx;
  close_ctx.AddMetadata("x-conav-session", s.session_id());
  close_ctx.AddMetadata("x-conav-api-key", root);
  v1::CloseSessionResponse closed;
  EXPECT_TRUE(stub_->CloseSession(&close_ctx, {}, &closed).ok());
  EXPECT_EQ(count_as(root), 0);
}

TEST_F(ServiceTest, AClientThatKeepsFailingIsAnsweredEverMoreSlowly) {
  const auto s = create();
  const auto fail_once = [&] { return wrong_token_call(s.session_id()); };
  for (int i = 0; i < AuthThrottle::kFreeFailures; ++i) fail_once();
  // Lower bounds only: the answer is held back at least this long.
  EXPECT_GE(fail_once(), AuthThrottle::kFirstDelay);
  EXPECT_GE(fail_once(), 2 * AuthThrottle::kFirstDelay);
  // Meanwhile the server answers everyone else at once, and a held-back answer comes at
  // shutdown at the latest (TearDown).
  wait_ready(s.session_id());
}

// Breaking it looks like: every failure answered in a millisecond or two, because the
// operator's valid call in between cleared the record (the throttle before issue 26).
TEST_F(ServiceTest, AValidCredentialBetweenGuessesDoesNotLiftTheThrottle) {
  start(session::ApiKeys::parse("ann operator aaaaaaaaaaaaaaaaaaaa\n", "keys"));
  const auto s = create(5.0, 800, nullptr, "aaaaaaaaaaaaaaaaaaaa");
  const auto guess = [&] { return wrong_token_call(s.session_id()); };
  const auto valid_call = [&] {
    grpc::ClientContext ctx;
    ctx.AddMetadata("x-conav-api-key", "aaaaaaaaaaaaaaaaaaaa");
    v1::ListSessionsResponse resp;
    EXPECT_TRUE(stub_->ListSessions(&ctx, {}, &resp).ok());
  };
  for (int i = 0; i < AuthThrottle::kFreeFailures; ++i) guess();
  valid_call();
  EXPECT_GE(guess(), AuthThrottle::kFirstDelay) << "the sixth guess, after a valid call";
  valid_call();
  EXPECT_GE(guess(), 2 * AuthThrottle::kFirstDelay) << "and the seventh";
}

TEST_F(ServiceTest, ClosingASessionEndsItsIdleStreamsAtOnceTheRobotStoppedFirst) {
  const auto s = create();
  wait_ready(s.session_id());
  grpc::ClientContext robot_ctx, pilot_ctx;
  authorize(&robot_ctx, s);
  authorize(&pilot_ctx, s);
  auto robot = stub_->Robot(&robot_ctx);
  auto pilot = stub_->Pilot(&pilot_ctx);
  ASSERT_TRUE(pilot->Write(command(1, 0.4, 0.0)));
  v1::GuidanceReply reply;
  ASSERT_TRUE(pilot->Read(&reply));
  past_learning(*pilot, command(1, 0.4, 0.0));
  v1::RobotState state;
  state.mutable_pose()->set_x_m(1.0);
  state.mutable_pose()->set_y_m(5.0);
  ASSERT_TRUE(robot->Write(state));
  v1::DriveCommand drive;
  ASSERT_TRUE(robot->Read(&drive));
  EXPECT_GT(drive.speed_mps(), 0.0) << "the pilot's command reached the robot";
  // Both streams now idle: nothing more is sent on them.
  grpc::ClientContext close_ctx;
  authorize(&close_ctx, s);
  v1::CloseSessionResponse closed;
  ASSERT_TRUE(stub_->CloseSession(&close_ctx, {}, &closed).ok());
  ASSERT_TRUE(robot->Read(&drive)) << "a zero twist before the end";
  EXPECT_EQ(drive.speed_mps(), 0.0);
  EXPECT_EQ(drive.yaw_rate_radps(), 0.0);
  EXPECT_TRUE(drive.pilot_stale());
  EXPECT_FALSE(robot->Read(&drive));
  EXPECT_EQ(robot->Finish().error_code(), grpc::StatusCode::CANCELLED);
  EXPECT_FALSE(pilot->Read(&reply));
  EXPECT_EQ(pilot->Finish().error_code(), grpc::StatusCode::CANCELLED);
}

TEST_F(ServiceTest, AStationThatReconnectsAtOnceIsNeverRefused) {
  const auto s = create();
  wait_ready(s.session_id());
  int refused = 0;
  for (int i = 0; i < 1000; ++i) {
    grpc::ClientContext ctx;
    authorize(&ctx, s);
    auto stream = stub_->Pilot(&ctx);
    v1::GuidanceReply r;
    if (!stream->Write(command(1, 0.2, 0.0)) || !stream->Read(&r)) ++refused;
    stream->WritesDone();
    if (!stream->Finish().ok()) ++refused;
  }
  EXPECT_EQ(refused, 0);
}

TEST_F(ServiceTest, ASessionWithNoStreamForItsTimeExpires) {
  const auto s = create();
  wait_ready(s.session_id());
  grpc::ClientContext ctx;
  authorize(&ctx, s);
  auto stream = stub_->Pilot(&ctx);
  v1::GuidanceReply r;
  ASSERT_TRUE(stream->Write(command(1, 0.2, 0.0)));
  ASSERT_TRUE(stream->Read(&r));
  clock_.advance(std::chrono::seconds(120));
  EXPECT_EQ(service_->expire_idle_sessions(), 0u) << "a stream is attached";
  stream->WritesDone();
  ASSERT_TRUE(stream->Finish().ok());
  clock_.advance(std::chrono::seconds(59));
  EXPECT_EQ(service_->expire_idle_sessions(), 0u) << "idle, but not for 60 s yet";
  clock_.advance(std::chrono::seconds(2));
  EXPECT_EQ(service_->expire_idle_sessions(), 1u);
  grpc::ClientContext get_ctx;
  watch(&get_ctx, s);
  v1::SessionInfo info;
  EXPECT_EQ(stub_->GetSession(&get_ctx, {}, &info).error_code(), grpc::StatusCode::NOT_FOUND);
}

TEST_F(ServiceTest, WatchersPerSessionAreBounded) {
  const auto s = create();
  wait_ready(s.session_id());
  // One at a time, each confirmed by its first snapshot, so the server sees them in order.
  struct Watcher {
    grpc::ClientContext ctx;
    std::unique_ptr<grpc::ClientReader<v1::SessionSnapshot>> reader;
  };
  std::vector<std::unique_ptr<Watcher>> watchers;
  v1::SessionSnapshot snap;
  for (int i = 0; i < 2; ++i) {
    auto w = std::make_unique<Watcher>();
    watch(&w->ctx, s);
    w->reader = stub_->Watch(&w->ctx, v1::WatchRequest{});
    ASSERT_TRUE(w->reader->Read(&snap)) << "watcher " << i;
    watchers.push_back(std::move(w));
  }
  {
    Watcher third;
    watch(&third.ctx, s);
    third.reader = stub_->Watch(&third.ctx, v1::WatchRequest{});
    EXPECT_FALSE(third.reader->Read(&snap));
    EXPECT_EQ(third.reader->Finish().error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  }
  watchers[1]->ctx.TryCancel();
  watchers[1]->reader->Finish();
  // The freed place is taken by the next (once the server has seen the cancel).
  bool watched = false;
  for (int i = 0; i < 100 && !watched; ++i) {
    Watcher again;
    watch(&again.ctx, s);
    again.reader = stub_->Watch(&again.ctx, v1::WatchRequest{});
    watched = again.reader->Read(&snap);
    again.ctx.TryCancel();
    again.reader->Finish();
    if (!watched) std::this_thread::sleep_for(10ms);  // Waiting for the server's OnDone.
  }
  EXPECT_TRUE(watched);
  watchers[0]->ctx.TryCancel();
  watchers[0]->reader->Finish();
}

}  // namespace
}  // namespace conav::service

namespace conav::service {
namespace {

/// A unicycle command (speed, yaw rate) stamped on the pilot's clock.
v1::PilotCommand unicycle_command(std::uint64_t seq, double speed, double yaw_rate, double stamp) {
  v1::PilotCommand c;
  c.set_seq(seq);
  c.set_speed_mps(speed);
  c.set_yaw_rate_radps(yaw_rate);
  c.set_stamp_s(stamp);
  return c;
}

TEST_F(ServiceTest, TheStationsLocalForceIsTheServersForTheSameCommand) {
  // The slow-link station renders F itself from a reply's set-point and the stylus now; with
  // no delay (the same u_ref the server saw) it must be the server's F, on both turn cues,
  // along a drive with the robot moving and the path changing.
  const auto expect_local_force_is_the_servers =
      [&](const v1::CreateSessionResponse& s, bool toward_safe_velocity, bool lookahead = false) {
        wait_ready(s.session_id());
        grpc::ClientContext pctx, rctx;
        authorize(&pctx, s);
        authorize(&rctx, s);
        auto pilot = stub_->Pilot(&pctx);
        auto robot = stub_->Robot(&rctx);
        double x = 1.0, y = 5.0, theta = 0.3;
        int compared = 0;
        for (std::uint64_t i = 1; i <= 200; ++i) {
          v1::RobotState state;
          state.set_seq(i);
          state.mutable_pose()->set_x_m(x);
          state.mutable_pose()->set_y_m(y);
          state.mutable_pose()->set_theta_rad(theta);
          v1::DriveCommand drive;
          ASSERT_TRUE(robot->Write(state));
          ASSERT_TRUE(robot->Read(&drive));
          const double speed = i % 17 == 0 ? 0.0 : 0.2 + 0.3 * std::sin(0.05 * i);  // Some zero.
          const double yaw = 0.8 * std::cos(0.07 * i);
          v1::GuidanceReply r;
          ASSERT_TRUE(pilot->Write(unicycle_command(i, speed, yaw, 100.0 + 0.01 * i)));
          ASSERT_TRUE(pilot->Read(&r));
          ASSERT_FALSE(r.planning());
          EXPECT_EQ(r.turn_cue() == v1::TURN_CUE_TOWARD_SAFE_VELOCITY, toward_safe_velocity);
          EXPECT_EQ(r.cbf_model(), lookahead ? v1::CBF_MODEL_LOOKAHEAD : v1::CBF_MODEL_POINT);
          EXPECT_EQ(r.command_stamp_s(), 100.0 + 0.01 * i) << "the stamp is echoed";
          const guidance::ForceSetpoint sp = convert::setpoint(r);
          const guidance::SetpointForce f =
              guidance::force_at(sp, guidance::command_velocity(sp, speed, yaw));
          EXPECT_NEAR(f.force_n.x(), r.force_n().x(), 1e-9);
          EXPECT_NEAR(f.force_n.y(), r.force_n().y(), 1e-9);
          EXPECT_NEAR(f.haptic.linear_n, r.force_linear_n(), 1e-9);
          EXPECT_NEAR(f.haptic.angular_n, r.force_angular_n(), 1e-9);
          EXPECT_EQ(f.zero_command, r.zero_command());
          if (f.force_n.norm() > 0.0) ++compared;
          // The robot moves as told, so the heading and the set-point change along the way.
          x += 0.02 * drive.speed_mps() * std::cos(theta);
          y += 0.02 * drive.speed_mps() * std::sin(theta);
          theta += 0.02 * drive.yaw_rate_radps();
        }
        EXPECT_GT(compared, 150) << "most steps had a force to compare";
        pilot->WritesDone();
        pilot->Finish();
        robot->WritesDone();
        robot->Finish();
      };
  expect_local_force_is_the_servers(create(), false);
  expect_local_force_is_the_servers(
      create(5.0, 800, nullptr, "",
             [](v1::CreateSessionRequest& req) {
               req.mutable_guidance()->set_turn_toward_safe_velocity(true);
             }),
      true);
  // The look-ahead model: u_ref = R(theta) [v, l omega], and its own split of the force.
  expect_local_force_is_the_servers(
      create(5.0, 800, nullptr, "",
             [](v1::CreateSessionRequest& req) {
               req.mutable_guidance()->set_cbf_model(v1::CBF_MODEL_LOOKAHEAD);
             }),
      false, true);
}

TEST_F(ServiceTest, WithTheShieldTheRobotIsToldTheFilteredCommandAndThatItWasFiltered) {
  const auto s = create(5.0, 800, nullptr, "", [](v1::CreateSessionRequest& req) {
    req.mutable_guidance()->set_cbf_model(v1::CBF_MODEL_LOOKAHEAD);
    req.mutable_guidance()->set_shield(true);
  });
  wait_ready(s.session_id());
  grpc::ClientContext pctx, rctx;
  authorize(&pctx, s);
  authorize(&rctx, s);
  auto pilot = stub_->Pilot(&pctx);
  auto robot = stub_->Robot(&rctx);
  v1::GuidanceReply reply;
  ASSERT_TRUE(pilot->Write(unicycle_command(1, 1.0, 0.0, 0.0)));  // Full speed ahead.
  ASSERT_TRUE(pilot->Read(&reply));
  past_learning(*pilot, unicycle_command(1, 1.0, 0.0, 0.0));
  EXPECT_EQ(reply.cbf_model(), v1::CBF_MODEL_LOOKAHEAD);
  EXPECT_NE(reply.force_n().x(), 0.0) << "the pilot still gets the force";
  // Facing the first obstacle of the map, 5 cm outside its CBF ring: slowed; facing away: not.
  const geometry::Circle o = geometry::builtin_scenario("default").map.obstacles.front();
  const double rho = std::sqrt(o.radius_m * o.radius_m + guidance::GuidanceParams{}.cbf.d_safe_m2);
  for (const double theta : {0.0, M_PI}) {
    v1::RobotState state;
    state.set_seq(theta == 0.0 ? 1 : 2);
    state.mutable_pose()->set_x_m(o.center.x() - rho - 0.05);
    state.mutable_pose()->set_y_m(o.center.y());
    state.mutable_pose()->set_theta_rad(theta);
    v1::DriveCommand drive;
    ASSERT_TRUE(robot->Write(state));
    ASSERT_TRUE(robot->Read(&drive));
    ASSERT_FALSE(drive.pilot_stale());
    if (theta == 0.0) {
      EXPECT_TRUE(drive.shielded());
      EXPECT_LT(drive.speed_mps(), 0.5);
    } else {
      EXPECT_FALSE(drive.shielded());
      EXPECT_DOUBLE_EQ(drive.speed_mps(), 1.0);
    }
  }
  pilot->WritesDone();
  pilot->Finish();
  robot->WritesDone();
  robot->Finish();
}

TEST_F(ServiceTest, ACommandHeldUpInTheLinkIsAnsweredButNeverDriven) {
  const auto s = create();
  wait_ready(s.session_id());
  grpc::ClientContext pctx, rctx;
  authorize(&pctx, s);
  authorize(&rctx, s);
  auto pilot = stub_->Pilot(&pctx);
  auto robot = stub_->Robot(&rctx);
  v1::RobotState state;
  state.mutable_pose()->set_x_m(1.0);
  state.mutable_pose()->set_y_m(5.0);
  const auto drive_now = [&] {
    v1::DriveCommand d;
    EXPECT_TRUE(robot->Write(state));
    EXPECT_TRUE(robot->Read(&d));
    return d;
  };
  // The pilot's clock is 1000 s off the server's: only differences count. Each command
  // arrives 10 ms after it was sent.
  double pilot_clock = 1000.0;
  v1::GuidanceReply r;
  for (std::uint64_t i = 1; i <= 40; ++i) {  // Past the stream's learning too.
    pilot_clock += 0.01;
    clock_.advance(10ms);
    ASSERT_TRUE(pilot->Write(unicycle_command(i, 0.3, 0.0, pilot_clock)));
    ASSERT_TRUE(pilot->Read(&r));
    EXPECT_FALSE(r.late());
  }
  EXPECT_EQ(drive_now().pilot_seq(), 40u);
  // A 2 s cut: the commands sent meanwhile (41..240) arrive all at once after it.
  const double cut_begins = pilot_clock;
  clock_.advance(2s);
  for (std::uint64_t i = 41; i <= 240; ++i) {
    ASSERT_TRUE(pilot->Write(unicycle_command(i, 0.5, 0.0, cut_begins + 0.01 * (i - 40))));
    ASSERT_TRUE(pilot->Read(&r));
    EXPECT_EQ(r.seq(), i);
    const double lag = 2.0 - 0.01 * static_cast<double>(i - 40);
    EXPECT_NEAR(r.lag_s(), lag, 1e-6);
    const v1::DriveCommand d = drive_now();
    if (std::abs(lag - 0.2) < 1e-6) continue;  // On the limit: either is right.
    EXPECT_EQ(r.late(), lag > 0.2) << i;
    // The robot never gets a command from before the cut: zero twist until a recent one.
    if (r.late()) {
      EXPECT_TRUE(d.pilot_stale()) << i;
      EXPECT_EQ(d.speed_mps(), 0.0);
    } else {
      EXPECT_FALSE(d.pilot_stale()) << i;
      EXPECT_EQ(d.pilot_seq(), i);
      EXPECT_GE(d.pilot_stamp_s(), cut_begins);
    }
  }
  // A new stream (another station, another clock) starts its own estimate.
  pilot->WritesDone();
  pilot->Finish();
  grpc::ClientContext p2;
  authorize(&p2, s);
  auto again = stub_->Pilot(&p2);
  ASSERT_TRUE(again->Write(unicycle_command(1, 0.2, 0.0, 5.0)));
  ASSERT_TRUE(again->Read(&r));
  EXPECT_FALSE(r.late());
  EXPECT_TRUE(drive_now().pilot_stale()) << "not before the new stream has run 200 ms";
  clock_.advance(200ms);
  ASSERT_TRUE(again->Write(unicycle_command(2, 0.2, 0.0, 5.2)));
  ASSERT_TRUE(again->Read(&r));
  EXPECT_FALSE(r.late());
  EXPECT_EQ(drive_now().pilot_seq(), 2u);
  // Unstamped commands (stamp 0) are never judged late; a non-finite stamp is refused.
  ASSERT_TRUE(again->Write(unicycle_command(3, 0.2, 0.0, 0.0)));
  ASSERT_TRUE(again->Read(&r));
  EXPECT_FALSE(r.late());
  ASSERT_TRUE(again->Write(unicycle_command(4, 0.2, 0.0, NAN)));
  ASSERT_TRUE(again->Read(&r));
  EXPECT_TRUE(r.rejected());
  EXPECT_TRUE(r.no_force());
  again->WritesDone();
  again->Finish();
  robot->WritesDone();
  robot->Finish();
}

// Breaking it looks like: a failover's clients asking again on their backoff schedule
// (100, 300, 700, 1,500 ms after the kill) when the lease ran out at, say, 800 ms: a 1.6 s
// gap where 0.8 s would do.
TEST(ServiceLeaseTest, ARobotRefusedForAnotherReplicasLeaseIsToldWhenItRunsOut) {
  planning::silence_planner_info_logs();
  session::MemoryStore store;
  store.set_shared(true);
  session::SteadyClock clock;
  session::ServerParams p;
  p.planner.max_nodes = 300;
  p.lease_s = 1.0;
  p.replica_name = "a";
  session::SessionManager a(p, clock);
  a.use_store(store, nullptr, 10ms);
  p.replica_name = "b";
  session::SessionManager b(p, clock);
  b.use_store(store, nullptr, 10ms);
  const geometry::Scenario sc = geometry::builtin_scenario("default");
  const session::SessionManager::Created made =
      a.create({"default", sc.start, sc.goal, p.planner, p.guidance});
  a.claim(made.session);  // a drives it (its keeper renews the lease every 1/3 s).

  ServiceHooks hooks;
  CoNavService service(b, hooks);
  int port = 0;
  grpc::ServerBuilder builder;
  builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port);
  builder.RegisterService(&service);
  const std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  const auto stub = v1::CoNav::NewStub(
      grpc::CreateChannel("127.0.0.1:" + std::to_string(port), grpc::InsecureChannelCredentials()));
  grpc::ClientContext ctx;
  ctx.AddMetadata("x-conav-session", made.id);
  ctx.AddMetadata("x-conav-token", made.token);
  auto robot = stub->Robot(&ctx);
  robot->WritesDone();
  const grpc::Status status = robot->Finish();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAVAILABLE) << status.error_message();
  EXPECT_THAT(status.error_message(), HasSubstr("replica 'a'"));
  const auto& md = ctx.GetServerTrailingMetadata();
  const auto it = md.find("x-conav-retry-after-ms");
  ASSERT_NE(it, md.end()) << "no word on when to ask again";
  const int ms = std::stoi(std::string(it->second.data(), it->second.size()));
  EXPECT_GT(ms, 0);
  EXPECT_LE(ms, 1000) << "never more than a lease";
  service.begin_shutdown();
  server->Shutdown(std::chrono::system_clock::now() + 2s);
}

}  // namespace
}  // namespace conav::service
