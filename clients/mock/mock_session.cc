#include "clients/mock/mock_session.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include "clients/common/connection.h"
#include "proto/convert/geometry_wire.h"
#include "proto/convert/reply_wire.h"
#include "server/core/sim/virtual_pilot.h"

namespace conav::mock {

namespace {

/// Asks until planning is done; empty when the session is ready, else why it failed.
std::string wait_until_planned(v1::CoNav::Stub& stub, const v1::CreateSessionResponse& created) {
  for (;;) {
    grpc::ClientContext ctx;
    clients::authorize(ctx, created.session_id(), created.watch_token());
    v1::GetSessionRequest get;
    v1::SessionInfo info;
    const grpc::Status s = stub.GetSession(&ctx, get, &info);
    if (!s.ok()) return clients::describe(s);
    if (info.state() == v1::SESSION_STATE_FAILED) return "planning failed: " + info.failure();
    if (info.state() != v1::SESSION_STATE_PLANNING) return "";
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace

MockResult run_mock_session(v1::CoNav::Stub& stub, const geometry::Scenario& scenario,
                            const MockOptions& o, bool record) {
  MockResult r;
  r.min_clearance_m = std::numeric_limits<double>::infinity();
  v1::CreateSessionRequest req;
  req.set_map_id(scenario.name);
  *req.mutable_start() = convert::to_proto(scenario.start);
  *req.mutable_goal() = convert::to_proto(scenario.goal);
  req.mutable_planner()->set_seed(o.seed);
  if (o.nodes != 0) req.mutable_planner()->set_max_nodes(o.nodes);
  v1::CreateSessionResponse created;
  {
    grpc::ClientContext ctx;
    clients::add_api_key(ctx, o.api_key);
    const grpc::Status s = stub.CreateSession(&ctx, req, &created);
    if (!s.ok()) {
      r.failed = true;
      r.error = clients::describe(s);
      return r;
    }
  }
  r.session_id = created.session_id();
  r.error = wait_until_planned(stub, created);
  if (!r.error.empty()) {
    r.failed = true;
    return r;
  }
  if (record) {
    grpc::ClientContext ctx;
    clients::authorize(ctx, created.session_id(), created.watch_token());
    v1::GetTreeRequest get;
    stub.GetTree(&ctx, get, &r.tree);
  }

  grpc::ClientContext pilot_ctx, robot_ctx;
  clients::authorize(pilot_ctx, created.session_id(), created.token());
  clients::authorize(robot_ctx, created.session_id(), created.token());
  auto pilot_stream = stub.Pilot(&pilot_ctx);
  auto robot_stream = stub.Robot(&robot_ctx);

  // The agreeable pilot follows the raw force only, so the CBF parameters are not used.
  sim::VirtualPilot pilot(sim::PilotKind::kAgreeable, 1.0, guidance::CbfParams{}, 0.0);
  Eigen::Vector2d x = scenario.start.position();
  double heading = scenario.start.theta;
  Eigen::Vector2d drive_velocity = Eigen::Vector2d::Zero();
  double round_trip_us = 0.0;
  const double dt = o.sim.dt_s;
  const auto steps = static_cast<std::size_t>(o.sim.time_limit_s / dt);
  const auto report_pose = [&](std::uint64_t seq) {
    v1::RobotState state;
    state.set_seq(seq);
    *state.mutable_pose() = convert::to_proto(geometry::Pose2{x.x(), x.y(), heading});
    v1::DriveCommand drive;
    if (!robot_stream->Write(state) || !robot_stream->Read(&drive)) return false;
    drive_velocity = convert::from_proto(drive.velocity_mps());
    return true;
  };
  bool streams_ok = report_pose(0);
  for (std::size_t k = 0; streams_ok && k < steps; ++k) {
    v1::PilotCommand command;
    command.set_seq(k);
    *command.mutable_velocity_mps() = convert::to_proto(pilot.command());
    v1::GuidanceReply reply;
    const auto t0 = std::chrono::steady_clock::now();
    if (!pilot_stream->Write(command) || !pilot_stream->Read(&reply)) {
      streams_ok = false;
      break;
    }
    round_trip_us +=
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    ++r.commands;
    const guidance::GuidanceOutput out = convert::guidance_output(reply);
    r.path_switches += out.new_path ? 1 : 0;
    if (record && k % 5 == 0) r.trajectory.push_back(x);
    if (out.at_goal) {
      r.reached_goal = true;
      r.time_s = static_cast<double>(k) * dt;
      break;
    }
    pilot.update(out, x, {}, {}, dt);  // Eq. (10).
    // The robot moves with the command it was last given, then says where it is.
    x += dt * drive_velocity;
    if (drive_velocity.norm() > 1e-9) heading = std::atan2(drive_velocity.y(), drive_velocity.x());
    for (const geometry::Circle& c : scenario.map.obstacles) {
      r.min_clearance_m =
          std::min(r.min_clearance_m, (x - c.center).norm() - c.radius_m - o.sim.robot_radius_m);
    }
    if (r.min_clearance_m < 0.0) {
      r.collided = true;
      r.time_s = static_cast<double>(k + 1) * dt;
      break;
    }
    streams_ok = report_pose(k + 1);
  }
  if (!streams_ok) {
    r.failed = true;
    r.error = "a stream broke";
  }
  if (!r.reached_goal && !r.collided && !r.failed) r.time_s = o.sim.time_limit_s;
  if (record) r.trajectory.push_back(x);
  r.mean_round_trip_us = r.commands ? round_trip_us / static_cast<double>(r.commands) : 0.0;
  pilot_stream->WritesDone();
  robot_stream->WritesDone();
  pilot_stream->Finish();
  robot_stream->Finish();
  return r;
}

}  // namespace conav::mock
