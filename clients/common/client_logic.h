#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "server/core/geometry/pose2.h"

namespace conav::clients {

using Clock = std::chrono::steady_clock;

/// Stylus -> pilot command, as in the seed's §IV-B: forward/back -> v, left/right -> omega,
/// with a deadband, a scale and limits; and the returned force back onto the same axes.
struct StylusMapping {
  double deadband_m = 0.004;
  double speed_per_m = 12.0;     ///< (m/s) per metre of stylus travel past the deadband.
  double yaw_rate_per_m = 30.0;  ///< (rad/s) per metre.
  double max_speed_mps = 1.0;
  double max_yaw_rate_radps = 2.0;
  double force_gain = 1.0;  ///< Stylus newtons per guidance newton.
  /// The server's bound on a reply's force (guidance.max_force_n), applied here too, to every
  /// force, whether the server sent it or the station computed it.
  double guidance_max_force_n = 25.0;
  double max_device_force_n = 3.3;  ///< The device's own limit: a Geomagic Touch's peak.

  struct Command {
    double speed_mps = 0.0;
    double yaw_rate_radps = 0.0;
  };
  /// A stylus inside the deadband on both axes (released to its centre) is u_ref = 0.
  Command to_command(const Eigen::Vector3d& stylus_m) const;
  /// (F_v, F_omega) of a guidance reply as a stylus force (x forward, y left): zero when
  /// either is not finite; each bounded by guidance_max_force_n; then scaled by force_gain and
  /// bounded by max_device_force_n.
  Eigen::Vector3d to_stylus_force(double force_linear_n, double force_angular_n) const;
};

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
