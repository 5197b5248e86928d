#include "clients/mock/mock_session.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include "clients/common/connection.h"

namespace conav::mock {

namespace {

v1::Pose2D to_proto(const geometry::Pose2& p) {
  v1::Pose2D out;
  out.set_x_m(p.x);
  out.set_y_m(p.y);
  out.set_theta_rad(p.theta);
  return out;
}

}  // namespace

MockResult run_mock_session(v1::CoNav::Stub& stub, const geometry::Scenario& scenario,
                            const MockOptions& o, bool record) {
  MockResult r;
  r.min_clearance_m = std::numeric_limits<double>::infinity();
  v1::CreateSessionRequest req;
  req.set_map_id(scenario.name);
  *req.mutable_start() = to_proto(scenario.start);
  *req.mutable_goal() = to_proto(scenario.goal);
  req.mutable_planner()->set_seed(o.seed);
  if (o.nodes != 0) req.mutable_planner()->set_max_nodes(o.nodes);
  v1::CreateSessionResponse created;
  {
    grpc::ClientContext ctx;
    const grpc::Status s = stub.CreateSession(&ctx, req, &created);
    if (!s.ok()) {
      r.failed = true;
      r.error = clients::describe(s);
      return r;
    }
  }
  r.session_id = created.session_id();
  // Planning runs on the server's pool: ask until it is done.
  for (;;) {
    grpc::ClientContext ctx;
    v1::GetSessionRequest get;
    get.set_session_id(r.session_id);
    v1::SessionInfo info;
    const grpc::Status s = stub.GetSession(&ctx, get, &info);
    if (!s.ok() || info.state() == v1::SESSION_STATE_FAILED) {
      r.failed = true;
      r.error = s.ok() ? "planning failed: " + info.failure() : clients::describe(s);
      return r;
    }
    if (info.state() != v1::SESSION_STATE_PLANNING) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (record) {
    grpc::ClientContext ctx;
    v1::GetTreeRequest get;
    get.set_session_id(r.session_id);
    stub.GetTree(&ctx, get, &r.tree);
  }

  grpc::ClientContext pilot_ctx, robot_ctx;
  clients::authorize(pilot_ctx, created.session_id(), created.token());
  clients::authorize(robot_ctx, created.session_id(), created.token());
  auto pilot = stub.Pilot(&pilot_ctx);
  auto robot = stub.Robot(&robot_ctx);

  Eigen::Vector2d x = scenario.start.position();
  double heading = scenario.start.theta;
  Eigen::Vector2d u_ref = Eigen::Vector2d::Zero();
  double round_trip_us = 0.0;
  const auto steps = static_cast<std::size_t>(o.time_limit_s / o.dt_s);
  for (std::size_t k = 0; k < steps; ++k) {
    v1::RobotState state;
    state.set_seq(k);
    state.mutable_pose()->set_x_m(x.x());
    state.mutable_pose()->set_y_m(x.y());
    state.mutable_pose()->set_theta_rad(heading);
    v1::DriveCommand drive;
    v1::PilotCommand command;
    command.set_seq(k);
    command.mutable_velocity_mps()->set_x(u_ref.x());
    command.mutable_velocity_mps()->set_y(u_ref.y());
    v1::GuidanceReply reply;
    const auto t0 = std::chrono::steady_clock::now();
    if (!robot->Write(state) || !robot->Read(&drive) || !pilot->Write(command) ||
        !pilot->Read(&reply)) {
      r.failed = true;
      r.error = "a stream broke";
      break;
    }
    round_trip_us +=
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    ++r.commands;
    r.path_switches += reply.new_path() ? 1 : 0;
    if (record && k % 5 == 0) r.trajectory.push_back(x);
    if (reply.at_goal()) {
      r.reached_goal = true;
      r.time_s = static_cast<double>(k) * o.dt_s;
      break;
    }
    // The agreeable pilot: u_ref' = F; at u_ref = 0 there is no force, so it engages the way
    // the guidance suggests.
    if (reply.zero_command()) {
      u_ref = {reply.u_cbf_mps().x(), reply.u_cbf_mps().y()};
    } else {
      u_ref += o.dt_s * Eigen::Vector2d(reply.force_n().x(), reply.force_n().y());
    }
    // The robot follows the drive command it was given: the pilot's command, via the server.
    const Eigen::Vector2d v(drive.velocity_mps().x(), drive.velocity_mps().y());
    x += o.dt_s * v;
    if (v.norm() > 1e-9) heading = std::atan2(v.y(), v.x());
    for (const geometry::Circle& c : scenario.map.obstacles) {
      r.min_clearance_m =
          std::min(r.min_clearance_m, (x - c.center).norm() - c.radius_m - o.robot_radius_m);
    }
    if (r.min_clearance_m < 0.0) {
      r.collided = true;
      r.time_s = static_cast<double>(k + 1) * o.dt_s;
      break;
    }
  }
  if (!r.reached_goal && !r.collided && !r.failed) r.time_s = o.time_limit_s;
  if (record) r.trajectory.push_back(x);
  r.mean_round_trip_us = r.commands ? round_trip_us / static_cast<double>(r.commands) : 0.0;
  pilot->WritesDone();
  robot->WritesDone();
  pilot->Finish();
  robot->Finish();
  return r;
}

}  // namespace conav::mock
