#pragma once

#include <cmath>

#include <Eigen/Core>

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

}  // namespace conav::geometry
