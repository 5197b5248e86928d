#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "server/core/geometry/pose2.h"
#include "server/core/stylus/stylus_mapping.h"

namespace conav::clients {

using Clock = std::chrono::steady_clock;

/// One mapping for the station, the simulators and the study (server/core/stylus).
using stylus::StylusMapping;

/// The share of a force to render `now` whose source was `born` (the station: the robot state
/// behind its set-point): 1 while it is fresh, then a linear ramp to 0 over `ramp` once it is
/// older than `stale_after` (never a jump: the stylus is in the pilot's hand); 0 with none.
double force_scale(std::optional<Clock::time_point> born, Clock::time_point now,
                   std::chrono::milliseconds stale_after, std::chrono::milliseconds ramp);

/// The robot's deadman: the last command holds while it is younger than the timeout; after
/// that, and before any command, zero twist.
class Deadman {
 public:
  explicit Deadman(std::chrono::milliseconds timeout) : timeout_(timeout) {}
  void on_command(double speed_mps, double yaw_rate_radps, Clock::time_point now);
  struct Twist {
    double speed_mps = 0.0;
    double yaw_rate_radps = 0.0;
    bool expired = true;
  };
  Twist current(Clock::time_point now) const;

 private:
  std::chrono::milliseconds timeout_;
  std::optional<Clock::time_point> last_;
  double v_ = 0.0, w_ = 0.0;
};

/// A pose in the base's odom frame, seen in the map frame whose pose of the odom origin is
/// `origin` (by default the session's start: a LIMO's odometry starts at 0, 0, 0).
geometry::Pose2 odom_to_map(const geometry::Pose2& origin, const geometry::Pose2& in_odom);

}  // namespace conav::clients
