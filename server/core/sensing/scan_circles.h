#pragma once

#include <vector>

#include "server/core/geometry/map.h"
#include "server/core/geometry/pose2.h"

namespace conav::sensing {

/// A planar laser scan as sensor_msgs/LaserScan carries it: beam i at angle
/// angle_min + i angle_increment in the laser's frame (x forward, counter-clockwise).
struct LaserScan {
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  double range_min_m = 0.0;
  double range_max_m = 0.0;
  std::vector<float> ranges_m;
};

/// How a scan becomes circles (README, "Obstacles from the laser").
struct ScanCircleParams {
  /// Consecutive returns belong to one object when they are closer than this, plus the gap
  /// the beams' spread leaves at their range (m).
  double cluster_gap_m = 0.15;
  std::size_t min_points = 4;  ///< Fewer returns are noise, not an obstacle.
  double min_radius_m = 0.05;  ///< A fit smaller than this gets this radius.
  /// A fit larger than this is a wall or another straight surface, not a round obstacle.
  double max_radius_m = 1.5;
};

/// @throws std::invalid_argument naming the first value out of range.
void validate(const ScanCircleParams& params);

/// The circles of one scan, in the map frame, for a laser at `laser_in_map` (the robot's pose
/// composed with the laser's mounting pose). Returns outside (range_min, range_max), and
/// non-finite ones, are no return. Each cluster of consecutive returns gets the algebraic
/// least-squares circle (Kasa) through its points, which finds the centre of a round object
/// from the arc a laser sees of it (an enclosing circle would put it on the arc's chord). A
/// cluster that does not bulge toward the laser (a wall, or a piece of one: the points stay
/// within 0.03 m, or 15 % of the half chord, of the chord), that fits no circle on the far
/// side of its points, or only one larger than max_radius_m, is dropped.
std::vector<geometry::Circle> scan_circles(const LaserScan& scan,
                                           const geometry::Pose2& laser_in_map,
                                           const ScanCircleParams& params);

}  // namespace conav::sensing
