#include "server/core/planning/egopolar.h"

#include <cmath>

#include "server/core/geometry/angle.h"

namespace conav::planning {

using geometry::wrap_angle;

EgoPolar egopolar(const geometry::Pose2& robot, const geometry::Pose2& target) {
  const double dx = target.x - robot.x;
  const double dy = target.y - robot.y;
  const double r = std::hypot(dx, dy);
  const double line_of_sight = r > 0.0 ? std::atan2(dy, dx) : target.theta;
  return EgoPolar{r, wrap_angle(target.theta - line_of_sight),
                  wrap_angle(robot.theta - line_of_sight)};
}

double target_heading_offset(double phi, const MetricParams& params) {
  return std::atan(-params.k_phi * phi);
}

double park_kuipers_distance(const geometry::Pose2& robot, const geometry::Pose2& target,
                             const MetricParams& params) {
  const EgoPolar e = egopolar(robot, target);
  const double kp = params.k_phi * e.phi;
  return std::sqrt(e.r * e.r + kp * kp) +
         params.k_delta * std::abs(e.delta - target_heading_offset(e.phi, params));
}

}  // namespace conav::planning
