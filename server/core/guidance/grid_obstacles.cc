#include "server/core/guidance/grid_obstacles.h"

namespace conav::guidance {

GridObstacles::GridObstacles(std::shared_ptr<const geometry::DistanceField> field, double range_m,
                             std::size_t max_cells)
    : field_(std::move(field)), range_m_(range_m), scratch_(max_cells) {}

void GridObstacles::update(const Eigen::Vector2d& at, std::vector<MovingCircle>& obstacles,
                           std::size_t first) {
  const bool in_place = obstacles.size() == first + last_count_;
  if (in_place && (at - last_at_).norm() < field_->grid().resolution_m) return;  // Still good.
  obstacles.resize(first);
  last_count_ = field_->nearby_cells(at, range_m_, scratch_);
  for (std::size_t i = 0; i < last_count_; ++i) {
    obstacles.push_back({scratch_[i], field_->cell_radius_m(), Eigen::Vector2d::Zero()});
  }
  last_at_ = at;
  ++searches_;
}

}  // namespace conav::guidance
