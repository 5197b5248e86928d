#pragma once

#include <span>

#include "server/core/geometry/pose2.h"
#include "server/core/guidance/lookahead.h"
#include "server/core/guidance/obstacle.h"

namespace conav::guidance {

/// What the shield's look-ahead check assumes of the base (README, "The safety shield").
struct BackupParams {
  double max_speed_mps = 1.0;
  double max_yaw_rate_radps = 2.0;
  double accel_mps2 = 1.0;  ///< The base's: a commanded reversal takes it this long.
  double yaw_accel_radps2 = 4.0;
  double hold_s = 0.1;     ///< A command is held this long before a backup takes over.
  double horizon_s = 1.5;  ///< How long a backup must keep clear.
  double step_s = 0.05;
  double d_safe_m2 = 0.5;       ///< Clear: the centre outside sqrt((r + R)^2 + d_safe).
  double robot_radius_m = 0.0;  ///< R, as CbfParams::robot_radius_m.
};

/// How clear the robot stays when it holds `command` for hold_s and then does the best of a
/// few backup manoeuvres (stop, full speed ahead or astern, each straight or turning either
/// way) for horizon_s, with the base's accelerations, the obstacles moving on at their
/// velocities: max over backups of min over time and obstacles of |x - o| - sqrt(r^2 +
/// d_safe). >= 0: the command leaves a way out.
double backup_margin(const geometry::Pose2& pose, const Twist& now, const Twist& command,
                     std::span<const MovingCircle> obstacles, const BackupParams& p);

}  // namespace conav::guidance
