#include "server/core/guidance/lookahead.h"

#include <cmath>

namespace conav::guidance {

Eigen::Vector2d lookahead_point(const Eigen::Vector2d& x, double theta, double l) {
  return x + l * Eigen::Vector2d(std::cos(theta), std::sin(theta));
}

Eigen::Vector2d lookahead_velocity(double v, double w, double theta, double l) {
  const double c = std::cos(theta), s = std::sin(theta);
  const double lw = l * w;
  return {c * v - s * lw, s * v + c * lw};
}

Eigen::Vector2d in_robot_frame(const Eigen::Vector2d& v, double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  return {c * v.x() + s * v.y(), -s * v.x() + c * v.y()};
}

Twist lookahead_twist(const Eigen::Vector2d& u, double theta, double l) {
  const Eigen::Vector2d b = in_robot_frame(u, theta);
  return {b.x(), b.y() / l};
}

}  // namespace conav::guidance
