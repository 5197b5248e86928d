#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "server/core/geometry/distance_field.h"
#include "server/core/guidance/obstacle.h"

namespace conav::guidance {

/// A grid map's blocking cells near the robot as CBF obstacles (docs/maps.md, "Safety on
/// grids"): the nearest cell found in each of `max_cells` sectors within `range_m`, each a
/// circle covering its cell. The search runs again only once the robot has moved a cell's
/// width since the last (at 1 kHz and walking pace, one step in a hundred): the circles are
/// real cells either way, and a cell that became nearest meanwhile is at most a cell nearer
/// than the one kept. Allocates nothing after construction.
class GridObstacles {
 public:
  GridObstacles(std::shared_ptr<const geometry::DistanceField> field, double range_m,
                std::size_t max_cells);

  /// Makes `obstacles[first..]` the cells near `at` (resizing within its capacity: reserve
  /// first + max_cells()).
  void update(const Eigen::Vector2d& at, std::vector<MovingCircle>& obstacles, std::size_t first);
  std::size_t max_cells() const { return scratch_.size(); }
  /// Searches so far (for tests and benchmarks).
  std::uint64_t searches() const { return searches_; }

 private:
  std::shared_ptr<const geometry::DistanceField> field_;
  double range_m_;
  std::vector<Eigen::Vector2d> scratch_;
  Eigen::Vector2d last_at_ = Eigen::Vector2d::Constant(1e300);
  std::size_t last_count_ = 0;
  std::uint64_t searches_ = 0;
};

}  // namespace conav::guidance
