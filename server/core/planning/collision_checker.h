#pragma once

#include <span>

#include <Eigen/Core>

#include "server/core/geometry/map.h"
#include "server/core/geometry/pose2.h"

namespace conav::planning {

/// Clearance tests of points and trajectories against a static map. A point is free when it
/// is at least `clearance_m` inside the bounds and at least `clearance_m` from every
/// obstacle's boundary and from the grid's blocking cells (by the map's distance field), the
/// clearance standing for the robot's radius plus a margin.
///
/// Trajectories are tested at their points. Points are at most a step apart (a few cm, well
/// below any sensible clearance), so between two points the robot can come closer than the
/// clearance by at most step^2 / (8 * obstacle radius): well under a millimetre here.
class CollisionChecker {
 public:
  /// @throws std::invalid_argument for an invalid map or a negative or non-finite clearance.
  CollisionChecker(geometry::Map map, double clearance_m);

  const geometry::Map& map() const { return map_; }
  double clearance_m() const { return clearance_m_; }

  bool is_free(const Eigen::Vector2d& p) const;
  /// True when every pose of `trajectory` is free.
  bool is_free(std::span<const geometry::Pose2> trajectory) const;

 private:
  geometry::Map map_;
  double clearance_m_;
  /// (radius + clearance)^2 per obstacle, so the inner loop needs no square root.
  std::vector<double> inflated_radius_sq_;
};

}  // namespace conav::planning
