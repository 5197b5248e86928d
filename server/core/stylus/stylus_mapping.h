#pragma once

#include <Eigen/Core>

namespace conav::stylus {

/// Stylus -> pilot command, as in the seed's §IV-B: forward/back -> v, left/right -> omega,
/// with a deadband, a scale and limits; and the returned force back onto the same axes.
struct StylusMapping {
  double deadband_m = 0.004;
  double speed_per_m = 12.0;     ///< (m/s) per metre of stylus travel past the deadband.
  double yaw_rate_per_m = 30.0;  ///< (rad/s) per metre.
  double max_speed_mps = 1.0;
  double max_yaw_rate_radps = 2.0;
  double force_gain = 1.0;          ///< Stylus newtons per guidance newton.
  double max_device_force_n = 3.3;  ///< The device's own limit: a Geomagic Touch's peak.

  struct Command {
    double speed_mps = 0.0;
    double yaw_rate_radps = 0.0;
  };
  /// A stylus inside the deadband on both axes (released to its centre) is u_ref = 0.
  Command to_command(const Eigen::Vector3d& stylus_m) const;
  /// (F_v, F_omega) of a guidance step as a stylus force (x forward, y left): zero when
  /// either is not finite; each bounded by `max_force_n` (the set-point's, i.e. the server's
  /// guidance.max_force_n); then scaled by force_gain and bounded by max_device_force_n.
  Eigen::Vector3d to_stylus_force(double force_linear_n, double force_angular_n,
                                  double max_force_n) const;
};

}  // namespace conav::stylus
