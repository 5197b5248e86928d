#pragma once

#include "conav/v1/conav.pb.h"
#include "server/core/geometry/pose2.h"
#include "server/core/sensing/obstacle_tracker.h"
#include "server/core/sensing/scan_circles.h"

namespace conav::clients {

/// conav-robot's laser, as the session's sensed obstacles: each scan's circles
/// (sensing::scan_circles) from the laser at the robot's pose composed with the laser's
/// mounting pose, followed over scans (sensing::ObstacleTracker) for their velocity.
class SensedObstacles {
 public:
  /// @throws std::invalid_argument for circle parameters out of range.
  explicit SensedObstacles(const geometry::Pose2& laser_on_base,
                           const sensing::ScanCircleParams& params = {});

  /// The sensed update for one scan taken at `robot_in_map`, at `stamp_s` (seconds,
  /// increasing): the nearest kMaxDynamicObstacles circles when a scan sees more (what the
  /// server takes in one update), with `sensed` set.
  v1::UpdateObstaclesRequest update(const sensing::LaserScan& scan,
                                    const geometry::Pose2& robot_in_map, double stamp_s);

 private:
  geometry::Pose2 laser_on_base_;
  sensing::ScanCircleParams params_;
  sensing::ObstacleTracker tracker_;
};

}  // namespace conav::clients
