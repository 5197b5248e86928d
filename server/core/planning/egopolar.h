#pragma once

#include "server/core/geometry/pose2.h"

namespace conav::planning {

/// Egocentric polar coordinates of a target pose seen from a robot pose (Park & Kuipers 2011;
/// seed Fig. 3). With lambda = atan2(y_t - y, x_t - x) the line of sight from robot to target:
///  * r     = distance between the positions (m),
///  * phi   = wrap(theta_t - lambda): the target's orientation w.r.t. the line of sight (rad),
///  * delta = wrap(theta_r - lambda): the robot's heading w.r.t. the line of sight (rad).
/// Under the unicycle x' = v cos(theta_r), y' = v sin(theta_r), theta_r' = omega this gives
/// r' = -v cos(delta), phi' = (v/r) sin(delta), delta' = omega + (v/r) sin(delta).
/// At r = 0 the line of sight is undefined; lambda is then taken as the target's heading.
struct EgoPolar {
  double r = 0.0;
  double phi = 0.0;
  double delta = 0.0;
};

/// The constants of the metric (seed eq. (3)-(4)); the seed uses 1.2 and 3.0 throughout.
struct MetricParams {
  double k_phi = 1.2;    ///< Weight of the target-orientation error; > 0.
  double k_delta = 3.0;  ///< Weight of the heading error w.r.t. the steering target; > 0.
};

/// Computes the egocentric polar coordinates of `target` seen from `robot`.
EgoPolar egopolar(const geometry::Pose2& robot, const geometry::Pose2& target);

/// delta*(phi) = atan(-k_phi * phi), seed eq. (4): the heading the robot should hold w.r.t. the
/// line of sight so that phi decays.
double target_heading_offset(double phi, const MetricParams& params);

/// The Park & Kuipers distance, seed eq. (3), from `robot` to `target`:
/// sqrt(r^2 + k_phi^2 phi^2) + k_delta |delta - delta*(phi)|. Asymmetric; >= r; 0 only for
/// equal poses. Units: metres, with radians weighted by the constants.
double park_kuipers_distance(const geometry::Pose2& robot, const geometry::Pose2& target,
                             const MetricParams& params);

}  // namespace conav::planning
