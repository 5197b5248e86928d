#include "clients/common/sensed_obstacles.h"

#include <algorithm>

#include "proto/convert/obstacles_wire.h"
#include "proto/convert/wire_limits.h"
#include "server/core/sensing/map_returns.h"

namespace conav::clients {

SensedObstacles::SensedObstacles(const geometry::Pose2& laser_on_base,
                                 const sensing::ScanCircleParams& params)
    : laser_on_base_(laser_on_base), params_(params) {
  sensing::validate(params_);
}

v1::UpdateObstaclesRequest SensedObstacles::update(const sensing::LaserScan& scan,
                                                   const geometry::Pose2& robot_in_map,
                                                   double stamp_s) {
  const geometry::Pose2 laser = laser_in_map(robot_in_map);
  std::vector<geometry::Circle> circles;
  if (field_) {
    sensing::LaserScan masked = scan;
    masked_ += sensing::mask_map_returns(masked, laser, *field_);
    circles = sensing::scan_circles(masked, laser, params_);
  } else {
    circles = sensing::scan_circles(scan, laser, params_);
  }
  if (circles.size() > convert::kMaxDynamicObstacles) {
    // Near ones matter first; the server would refuse the whole update otherwise.
    const Eigen::Vector2d at = robot_in_map.position();
    std::nth_element(circles.begin(),
                     circles.begin() + static_cast<std::ptrdiff_t>(convert::kMaxDynamicObstacles),
                     circles.end(), [&](const geometry::Circle& a, const geometry::Circle& b) {
                       return (a.center - at).squaredNorm() < (b.center - at).squaredNorm();
                     });
    circles.resize(convert::kMaxDynamicObstacles);
  }
  v1::UpdateObstaclesRequest req;
  req.set_sensed(true);
  convert::fill(tracker_.update(circles, stamp_s), req.mutable_obstacles());
  return req;
}

}  // namespace conav::clients
