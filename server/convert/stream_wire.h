#pragma once

#include <string>

#include "conav/v1/conav.pb.h"
#include "server/core/guidance/guidance.h"
#include "server/session/session.h"

namespace conav::convert {

/// The streams' messages between conav.v1 and the session layer (the server's side of the
/// wire; the reply's set-point, which stations read too, is proto/convert/reply_wire.h).
/// Streamed input is never an error: a command or state that cannot be used is answered
/// with `rejected` and its reason, and the stream goes on.

/// Why a streamed message cannot be used: `reason` for metrics ("non_finite",
/// "out_of_range"), `message` for people; both empty when it can.
struct WireProblem {
  std::string_view reason;
  std::string message;
  explicit operator bool() const { return !message.empty(); }
};

/// Why the command cannot be used (NaN, infinities, beyond the limits), if it cannot.
WireProblem pilot_command_problem(const v1::PilotCommand& command);
/// For a command whose pilot_command_problem() is empty.
session::PilotInput from_proto(const v1::PilotCommand& command);

/// The reply to one command (its `seq` and compute time are the caller's), its set-point
/// included.
void fill(const session::PilotResult& result, v1::GuidanceReply* out);

/// Clear() that keeps the vectors' storage for the next reply: protobuf 3.21 deletes a proto3
/// message field on Clear(), five allocations a command. The vectors are present (zero until
/// filled) on every reply; a proto3 reader cannot tell zero from absent.
void clear_for_reuse(v1::GuidanceReply* reply);
void clear_for_reuse(v1::DriveCommand* command);

/// Why the state cannot be used, if it cannot.
WireProblem robot_state_problem(const v1::RobotState& state);
/// For a state whose robot_state_problem() is empty.
session::RobotInput from_proto(const v1::RobotState& state);
void fill(const session::DriveResult& drive, v1::DriveCommand* out);

}  // namespace conav::convert
