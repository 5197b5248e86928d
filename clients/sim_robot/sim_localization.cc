#include "clients/sim_robot/sim_localization.h"

#include <cmath>

namespace conav::clients {

geometry::Pose2 inverse(const geometry::Pose2& p) {
  const double c = std::cos(p.theta), s = std::sin(p.theta);
  return {-(c * p.x + s * p.y), s * p.x - c * p.y, geometry::wrap_angle(-p.theta)};
}

geometry::Pose2 DriftingOdometry::reported(const geometry::Pose2& truth) const {
  return compose(inverse(drift()), truth);
}

geometry::Pose2 DriftingOdometry::map_to_odom() const { return compose(origin_, drift()); }

}  // namespace conav::clients
