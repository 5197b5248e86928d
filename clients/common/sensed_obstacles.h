#pragma once

#include <cstdint>
#include <memory>

#include "conav/v1/conav.pb.h"
#include "server/core/geometry/distance_field.h"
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
  /// The map the robot drives in: with a grid, the returns on its walls are masked
  /// (sensing::mask_map_returns) before the scan becomes circles.
  void set_map(std::shared_ptr<const geometry::DistanceField> field) { field_ = std::move(field); }
  /// Where the laser is when the robot is at `robot_in_map`.
  geometry::Pose2 laser_in_map(const geometry::Pose2& robot_in_map) const {
    return geometry::compose(robot_in_map, laser_on_base_);
  }
  /// Returns masked as the map's walls so far.
  std::uint64_t masked() const { return masked_; }
  /// The robot's pose jumped (a relocalization): the obstacles seen since are followed afresh,
  /// so the jump does not read as their motion.
  void relocalized() { tracker_ = sensing::ObstacleTracker(); }

 private:
  geometry::Pose2 laser_on_base_;
  sensing::ScanCircleParams params_;
  sensing::ObstacleTracker tracker_;
  std::shared_ptr<const geometry::DistanceField> field_;
  std::uint64_t masked_ = 0;
};

}  // namespace conav::clients
