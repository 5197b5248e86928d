#pragma once

#include <string_view>

#include "server/core/geometry/pose2.h"

namespace conav::sim {

/// Which robot a trial moves.
enum class RobotKind {
  kPoint,     ///< The seed's: x' = u_ref, the virtual pilot's planar command.
  kUnicycle,  ///< A LIMO-like unicycle driven through the stylus (unicycle.h).
};

/// "point", "unicycle".
std::string_view to_string(RobotKind kind);
/// @throws std::invalid_argument for any other name.
RobotKind parse_robot_kind(std::string_view name);

/// The unicycle's limits. Speed: an AgileX LIMO's 1 m/s; the turn rate is the stylus mapping's
/// (and the look-ahead CBF's) 2 rad/s; the accelerations are ours (the LIMO's data sheet gives
/// none): 1 m/s^2 and 4 rad/s^2, about what its hub motors reach with a passenger-less base.
struct UnicycleParams {
  RobotKind kind = RobotKind::kPoint;  ///< Chosen per run (not a key of the study file).
  double max_speed_mps = 1.0;
  double max_yaw_rate_radps = 2.0;
  double max_accel_mps2 = 1.0;
  double max_yaw_accel_radps2 = 4.0;
};

/// @throws std::invalid_argument naming the first value out of range.
void validate(const UnicycleParams& params);

/// The unicycle's state: pose and the twist it is moving at.
struct UnicycleState {
  geometry::Pose2 pose;
  double speed_mps = 0.0;
  double yaw_rate_radps = 0.0;
};

/// One step of length dt_s toward the commanded twist: each of v and omega moves toward its
/// command (clamped to the limits) by at most the acceleration limit times dt, then the pose
/// follows the new twist along the exact arc.
void step_unicycle(UnicycleState& state, double speed_cmd_mps, double yaw_rate_cmd_radps,
                   const UnicycleParams& params, double dt_s);

}  // namespace conav::sim
