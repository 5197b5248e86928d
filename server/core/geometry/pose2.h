#pragma once

#include <cmath>

#include <Eigen/Core>

#include "server/core/geometry/angle.h"

namespace conav::geometry {

/// A planar pose in the map frame: position in metres, heading in radians (counter-clockwise
/// from the map's +x axis).
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  Eigen::Vector2d position() const { return {x, y}; }
  /// Unit vector along the heading.
  Eigen::Vector2d heading() const { return {std::cos(theta), std::sin(theta)}; }
  bool is_finite() const { return std::isfinite(x) && std::isfinite(y) && std::isfinite(theta); }

  friend bool operator==(const Pose2&, const Pose2&) = default;
};

/// `local`, a pose in the frame `frame` (itself a pose in the map), as a pose in the map: an
/// odometry pose through the odom frame's origin, a laser's mounting pose through the robot's.
inline Pose2 compose(const Pose2& frame, const Pose2& local) {
  const double c = std::cos(frame.theta), s = std::sin(frame.theta);
  return {frame.x + c * local.x - s * local.y, frame.y + s * local.x + c * local.y,
          wrap_angle(frame.theta + local.theta)};
}

}  // namespace conav::geometry
