#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "conav/v1/conav.grpc.pb.h"
#include "server/core/geometry/scenario.h"
#include "server/core/sim/study_params.h"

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
  sim::SimParams sim;  ///< Step, time limit and robot radius: the study's by default.
  std::uint32_t seed = 1;
  std::uint32_t nodes = 0;  ///< 0: the server's default.
  std::string api_key;      ///< For CreateSession, when the server has API keys.
};

/// Creates a session on `scenario` and drives it to the goal: the study's virtual agreeable
/// pilot (sim::VirtualPilot, u_ref' = F, seed eq. (10)) on the Pilot stream, fed the guidance
/// output each reply carries, and a simulated point robot on the Robot stream that moves with
/// the drive command it is given (the pilot's latest command, relayed by the server) and
/// reports its pose before the next command. So its metrics mean what conav-sim's do; the
/// robot acts on each command one step after the pilot gave it, as a real robot would, where
/// the study's robot acts on it at once. Never throws: failures are in the result.
MockResult run_mock_session(v1::CoNav::Stub& stub, const geometry::Scenario& scenario,
                            const MockOptions& options, bool record);

}  // namespace conav::mock
