#pragma once

#include <string>

#include <grpcpp/grpcpp.h>

#include "conav/v1/conav.pb.h"
#include "server/core/geometry/map.h"
#include "server/core/geometry/pose2.h"
#include "server/session/service_error.h"
#include "server/session/session.h"

namespace conav::service {

/// proto <-> core structs, and the checks of untrusted input that go with them (once, here).

geometry::Pose2 from_proto(const v1::Pose2D& p);
v1::Pose2D to_proto(const geometry::Pose2& p);
v1::Vector2 to_proto(const Eigen::Vector2d& v);
geometry::Map from_proto(const v1::Map& m);
v1::Map to_proto(const geometry::Map& m, const std::string& name);
void fill(const session::SessionInfo& info, v1::SessionInfo* out);

/// The status an API error maps to.
grpc::Status to_status(const session::ServiceError& e);
/// @throws session::ServiceError(kInvalidArgument) when a pose has a non-finite value.
geometry::Pose2 checked_pose(const v1::Pose2D& p, const char* field);

/// Empty when the command is usable; otherwise why not (NaN, infinities, beyond limits).
std::string pilot_command_problem(const v1::PilotCommand& c);
session::PilotInput to_input(const v1::PilotCommand& c);
/// Empty when the robot state is usable; otherwise why not.
std::string robot_state_problem(const v1::RobotState& s);

}  // namespace conav::service
