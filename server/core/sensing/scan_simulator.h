#pragma once

#include <cstdint>
#include <random>
#include <span>

#include "server/core/geometry/map.h"
#include "server/core/geometry/pose2.h"
#include "server/core/sensing/scan_circles.h"

namespace conav::sensing {

/// What a simulated laser is like: a LIMO's 2-D lidar by default (360 beams over a full turn,
/// 0.1-12 m), ranges with Gaussian noise.
struct LaserModel {
  std::size_t beams = 360;
  double range_min_m = 0.1;
  double range_max_m = 12.0;
  double range_noise_m = 0.01;  ///< Standard deviation.
};

/// One scan of `circles` and the map's bounds (the room's walls) from a laser at
/// `laser_in_map`: each beam's range is its nearest hit, plus noise; a beam that hits
/// nothing within range_max returns +infinity (as ROS drivers report no return).
LaserScan simulate_scan(std::span<const geometry::Circle> circles, const geometry::Bounds& walls,
                        const geometry::Pose2& laser_in_map, const LaserModel& model,
                        std::mt19937_64& rng);

}  // namespace conav::sensing
