#pragma once

#include <cmath>

#include <Eigen/Core>

#include "server/core/geometry/map.h"

namespace conav::sensing {

/// An obstacle of a simulated world that moves: from `start` at `velocity_mps` for `span_m`
/// metres, back to the start at the same speed, and so on (a person pacing across a corridor).
/// Deterministic in time, so a test knows where it is; at rest when the velocity is zero.
struct ShuttlingCircle {
  geometry::Circle start;
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();
  double span_m = 0.0;

  /// Where it is `t_s` seconds after the world started.
  geometry::Circle at(double t_s) const {
    const double speed = velocity_mps.norm();
    if (speed == 0.0 || span_m <= 0.0) return start;
    const double s = std::fmod(speed * t_s, 2.0 * span_m);  // Path length into the cycle.
    const double d = s <= span_m ? s : 2.0 * span_m - s;
    return {start.center + velocity_mps / speed * d, start.radius_m};
  }
};

}  // namespace conav::sensing
