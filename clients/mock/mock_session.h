#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "conav/v1/conav.grpc.pb.h"
#include "server/core/geometry/scenario.h"

namespace conav::mock {

/// What one mock session measured (the metrics conav-sim reports).
struct MockResult {
  std::string session_id;
  bool reached_goal = false;
  bool collided = false;
  bool failed = false;  ///< The session never became ready, or a stream broke.
  std::string error;
  double time_s = 0.0;  ///< Simulated time to the goal (or the end).
  double min_clearance_m = 0.0;
  std::size_t path_switches = 0;
  std::size_t commands = 0;
  double mean_round_trip_us = 0.0;
  std::vector<Eigen::Vector2d> trajectory;
  v1::TreeResponse tree;
};

struct MockOptions {
  double dt_s = 0.02;          ///< Simulated step; k_f dt must stay below 1.
  double time_limit_s = 90.0;  ///< Simulated.
  double robot_radius_m = 0.2;
  std::uint32_t seed = 1;
  std::uint32_t nodes = 0;  ///< 0: the server's default.
};

/// Creates a session on `scenario` and drives it to the goal: a virtual agreeable pilot
/// (u_ref' = F, seed eq. (10); it engages along u_cbf when its command is zero, since F = 0
/// there) on the Pilot stream, a simulated point robot (x' = the drive command's velocity) on
/// the Robot stream. Never throws: failures are in the result.
MockResult run_mock_session(v1::CoNav::Stub& stub, const geometry::Scenario& scenario,
                            const MockOptions& options, bool record);

}  // namespace conav::mock
