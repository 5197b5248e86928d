#pragma once

#include <Eigen/Core>

namespace conav::guidance {

/// An obstacle as the CBF sees it: a circle in the map frame (m) and its velocity (m/s;
/// zero for static obstacles).
struct MovingCircle {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius_m = 0.0;
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();
};

}  // namespace conav::guidance
