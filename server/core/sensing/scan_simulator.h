#pragma once

#include <cstdint>
#include <random>
#include <span>

#include "server/core/geometry/map.h"
#include "server/core/geometry/occupancy_grid.h"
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

/// One scan of `circles`, the map's bounds (the room's walls) and, given one, a grid's
/// blocking cells (a building's walls and furniture, as its map draws them) from a laser at
/// `laser_in_map`: each beam's range is its nearest hit, plus noise; a beam that hits
/// nothing within range_max returns +infinity (as ROS drivers report no return).
LaserScan simulate_scan(std::span<const geometry::Circle> circles, const geometry::Bounds& walls,
                        const geometry::Pose2& laser_in_map, const LaserModel& model,
                        std::mt19937_64& rng, const geometry::OccupancyGrid* grid = nullptr);

/// The distance along the unit ray (o, d) to circle c (its near side), or +infinity.
double ray_circle(const Eigen::Vector2d& o, const Eigen::Vector2d& d, const geometry::Circle& c);
/// The distance along the unit ray (o, d) to the walls of the room `b`, from inside it.
double ray_walls(const Eigen::Vector2d& o, const Eigen::Vector2d& d, const geometry::Bounds& b);

/// The distance along the unit ray (o, d) in the map to the first blocking cell of `grid`
/// (OccupancyGrid::blocks) it enters, 0 when o is in one, +infinity when none within
/// `max_m`. Cells off the grid block nothing here (a laser sees only what the map holds).
/// A cell-by-cell walk (Amanatides and Woo, 1987): exact for the cells' squares.
double ray_grid(const geometry::OccupancyGrid& grid, const Eigen::Vector2d& o,
                const Eigen::Vector2d& d, double max_m);

}  // namespace conav::sensing
