#include "server/service/translate.h"

#include <cmath>
#include <sstream>

namespace conav::service {

using session::ErrorCode;
using session::ServiceError;

namespace {
constexpr double kMaxSpeedMps = 10.0;
constexpr double kMaxYawRateRadps = 20.0;
constexpr double kMaxCoordinateM = 1e6;

bool finite_all(std::initializer_list<double> values) {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}
}  // namespace

geometry::Pose2 from_proto(const v1::Pose2D& p) { return {p.x_m(), p.y_m(), p.theta_rad()}; }

v1::Pose2D to_proto(const geometry::Pose2& p) {
  v1::Pose2D out;
  out.set_x_m(p.x);
  out.set_y_m(p.y);
  out.set_theta_rad(p.theta);
  return out;
}

v1::Vector2 to_proto(const Eigen::Vector2d& v) {
  v1::Vector2 out;
  out.set_x(v.x());
  out.set_y(v.y());
  return out;
}

geometry::Map from_proto(const v1::Map& m) {
  geometry::Map out;
  out.bounds = {m.x_min_m(), m.y_min_m(), m.x_max_m(), m.y_max_m()};
  for (const v1::Circle& c : m.obstacles()) {
    out.obstacles.push_back({Eigen::Vector2d(c.x_m(), c.y_m()), c.radius_m()});
  }
  return out;
}

v1::Map to_proto(const geometry::Map& m, const std::string& name) {
  v1::Map out;
  out.set_name(name);
  out.set_x_min_m(m.bounds.x_min);
  out.set_y_min_m(m.bounds.y_min);
  out.set_x_max_m(m.bounds.x_max);
  out.set_y_max_m(m.bounds.y_max);
  for (const geometry::Circle& c : m.obstacles) {
    v1::Circle* o = out.add_obstacles();
    o->set_x_m(c.center.x());
    o->set_y_m(c.center.y());
    o->set_radius_m(c.radius_m);
  }
  return out;
}

void fill(const session::SessionInfo& i, v1::SessionInfo* out) {
  out->set_session_id(i.id);
  out->set_map_id(i.map_id);
  switch (i.state) {
    case session::SessionState::kPlanning:
      out->set_state(v1::SESSION_STATE_PLANNING);
      break;
    case session::SessionState::kReady:
      out->set_state(v1::SESSION_STATE_READY);
      break;
    case session::SessionState::kFailed:
      out->set_state(v1::SESSION_STATE_FAILED);
      break;
    case session::SessionState::kAtGoal:
      out->set_state(v1::SESSION_STATE_AT_GOAL);
      break;
  }
  *out->mutable_start() = to_proto(i.start);
  *out->mutable_goal() = to_proto(i.goal);
  *out->mutable_robot_pose() = to_proto(i.robot_pose);
  out->set_tree_nodes(static_cast<std::uint32_t>(i.tree_nodes));
  out->set_path_id(i.path_id);
  out->set_plan_time_s(i.plan_time_s);
  out->set_shared_tree(i.shared_tree);
  out->set_failure(i.failure);
  out->set_pilot_connected(i.pilot_connected);
  out->set_robot_connected(i.robot_connected);
  out->set_watchers(static_cast<std::uint32_t>(i.watchers));
}

grpc::Status to_status(const ServiceError& e) {
  grpc::StatusCode code = grpc::StatusCode::INTERNAL;
  switch (e.code()) {
    case ErrorCode::kInvalidArgument:
      code = grpc::StatusCode::INVALID_ARGUMENT;
      break;
    case ErrorCode::kNotFound:
      code = grpc::StatusCode::NOT_FOUND;
      break;
    case ErrorCode::kUnauthenticated:
      code = grpc::StatusCode::UNAUTHENTICATED;
      break;
    case ErrorCode::kFailedPrecondition:
      code = grpc::StatusCode::FAILED_PRECONDITION;
      break;
    case ErrorCode::kResourceExhausted:
      code = grpc::StatusCode::RESOURCE_EXHAUSTED;
      break;
    case ErrorCode::kUnavailable:
      code = grpc::StatusCode::UNAVAILABLE;
      break;
  }
  return grpc::Status(code, e.what());
}

geometry::Pose2 checked_pose(const v1::Pose2D& p, const char* field) {
  if (!finite_all({p.x_m(), p.y_m(), p.theta_rad()})) {
    std::ostringstream s;
    s << field << " must be finite, got (" << p.x_m() << ", " << p.y_m() << ", " << p.theta_rad()
      << ")";
    throw ServiceError(ErrorCode::kInvalidArgument, s.str());
  }
  return from_proto(p);
}

std::string pilot_command_problem(const v1::PilotCommand& c) {
  std::ostringstream s;
  if (c.has_velocity_mps()) {
    const double vx = c.velocity_mps().x(), vy = c.velocity_mps().y();
    if (!finite_all({vx, vy})) {
      s << "velocity_mps must be finite, got (" << vx << ", " << vy << ")";
    } else if (std::hypot(vx, vy) > kMaxSpeedMps) {
      s << "velocity_mps is " << std::hypot(vx, vy) << " m/s; at most " << kMaxSpeedMps;
    }
    return s.str();
  }
  if (!finite_all({c.speed_mps(), c.yaw_rate_radps()})) {
    s << "speed_mps and yaw_rate_radps must be finite, got " << c.speed_mps() << " and "
      << c.yaw_rate_radps();
  } else if (std::abs(c.speed_mps()) > kMaxSpeedMps) {
    s << "speed_mps is " << c.speed_mps() << "; at most " << kMaxSpeedMps << " in magnitude";
  } else if (std::abs(c.yaw_rate_radps()) > kMaxYawRateRadps) {
    s << "yaw_rate_radps is " << c.yaw_rate_radps() << "; at most " << kMaxYawRateRadps;
  }
  return s.str();
}

session::PilotInput to_input(const v1::PilotCommand& c) {
  session::PilotInput in;
  in.planar = c.has_velocity_mps();
  in.velocity_mps = {c.velocity_mps().x(), c.velocity_mps().y()};
  in.speed_mps = c.speed_mps();
  in.yaw_rate_radps = c.yaw_rate_radps();
  return in;
}

std::string robot_state_problem(const v1::RobotState& r) {
  std::ostringstream s;
  const v1::Pose2D& p = r.pose();
  if (!finite_all({p.x_m(), p.y_m(), p.theta_rad(), r.speed_mps(), r.yaw_rate_radps()})) {
    s << "pose, speed and yaw rate must be finite";
  } else if (std::abs(p.x_m()) > kMaxCoordinateM || std::abs(p.y_m()) > kMaxCoordinateM) {
    s << "pose (" << p.x_m() << ", " << p.y_m() << ") is beyond " << kMaxCoordinateM << " m";
  }
  return s.str();
}

}  // namespace conav::service
