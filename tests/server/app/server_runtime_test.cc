// The server's start-up as its main runs it, in process: ServerRuntime on loopback port 0.
#include "server/app/server_runtime.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "conav/v1/conav.grpc.pb.h"
#include "server/core/planning/plan_tree.h"

namespace conav::app {
namespace {

using ::testing::HasSubstr;

ServerConfig loopback_config() {
  ServerConfig c = default_server_config();
  c.listen = "127.0.0.1:0";
  c.metrics_listen = "";
  c.params.replica_name = "test-replica";
  c.params.planner.max_nodes = 300;
  return c;
}

TEST(ServerRuntimeTest, ItListensServesTheApiAndNamesItsReplica) {
  planning::silence_planner_info_logs();
  ServerConfig c = loopback_config();
  c.http_listen = "127.0.0.1:0";
  ServerRuntime server(c);
  ASSERT_GT(server.port(), 0);
  EXPECT_GT(server.page_port(), 0) << "the operator page is up with http_listen";
  auto stub = v1::CoNav::NewStub(grpc::CreateChannel("127.0.0.1:" + std::to_string(server.port()),
                                                     grpc::InsecureChannelCredentials()));
  grpc::ClientContext ctx;
  v1::CreateSessionRequest req;
  req.mutable_start()->set_x_m(1.0);
  req.mutable_start()->set_y_m(5.0);
  req.mutable_goal()->set_x_m(9.0);
  req.mutable_goal()->set_y_m(5.0);
  v1::CreateSessionResponse resp;
  ASSERT_TRUE(stub->CreateSession(&ctx, req, &resp).ok());
  EXPECT_FALSE(resp.session_id().empty());
  const auto replica = ctx.GetServerInitialMetadata().find("x-conav-replica");
  ASSERT_NE(replica, ctx.GetServerInitialMetadata().end());
  EXPECT_EQ(std::string(replica->second.data(), replica->second.size()), "test-replica");
  // The pilot's and the robot's streams name it once too, without the interceptor.
  const auto streams_replica = [](const grpc::ClientContext& call) {
    const auto& md = call.GetServerInitialMetadata();
    const auto [first, last] = md.equal_range("x-conav-replica");
    std::vector<std::string> names;
    for (auto it = first; it != last; ++it)
      names.emplace_back(it->second.data(), it->second.size());
    return names;
  };
  {
    grpc::ClientContext pilot_ctx;
    pilot_ctx.AddMetadata("x-conav-session", resp.session_id());
    pilot_ctx.AddMetadata("x-conav-token", resp.token());
    auto pilot = stub->Pilot(&pilot_ctx);
    v1::GuidanceReply reply;  // The initial metadata comes with the first reply.
    ASSERT_TRUE(pilot->Write(v1::PilotCommand{}));
    ASSERT_TRUE(pilot->Read(&reply));
    EXPECT_EQ(streams_replica(pilot_ctx), std::vector<std::string>{"test-replica"});
    grpc::ClientContext robot_ctx;
    robot_ctx.AddMetadata("x-conav-session", resp.session_id());
    robot_ctx.AddMetadata("x-conav-token", resp.token());
    auto robot = stub->Robot(&robot_ctx);
    v1::DriveCommand drive;
    ASSERT_TRUE(robot->Write(v1::RobotState{}));
    ASSERT_TRUE(robot->Read(&drive));
    EXPECT_EQ(streams_replica(robot_ctx), std::vector<std::string>{"test-replica"});
    pilot->WritesDone();
    robot->WritesDone();
    EXPECT_TRUE(pilot->Finish().ok());
    EXPECT_TRUE(robot->Finish().ok());
  }
  EXPECT_EQ(server.manager().all().size(), 1u);
  server.housekeeping();  // Nothing idle long enough: nothing expires.
  EXPECT_EQ(server.manager().all().size(), 1u);
  server.stop();
  server.stop();  // Twice is once.
}

TEST(ServerRuntimeTest, WhatCannotStartIsOneLineNamingThePart) {
  ServerConfig bad_store = loopback_config();
  bad_store.store = "sqlite:///nonexistent-conav-dir/s.db";
  try {
    ServerRuntime server(bad_store);
    ADD_FAILURE() << "started on a store it cannot open";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("store: cannot open the SQLite store"));
  }
  ServerConfig bad_page = loopback_config();
  bad_page.http_listen = "not-an-address:1";
  try {
    ServerRuntime server(bad_page);
    ADD_FAILURE() << "started with a page it cannot serve";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("operator page:"));
  }
}

}  // namespace
}  // namespace conav::app
