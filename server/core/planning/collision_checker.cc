#include "server/core/planning/collision_checker.h"

#include <cmath>

#include "server/core/common/check.h"
#include "server/core/geometry/distance_field.h"

namespace conav::planning {

CollisionChecker::CollisionChecker(geometry::Map map, double clearance_m)
    : map_(std::move(map)), clearance_m_(clearance_m) {
  geometry::validate_map(map_);
  CONAV_THROW_UNLESS(std::isfinite(clearance_m_) && clearance_m_ >= 0.0,
                     "clearance_m must be finite and >= 0, got " << clearance_m_);
  inflated_radius_sq_.reserve(map_.obstacles.size());
  for (const geometry::Circle& c : map_.obstacles) {
    const double r = c.radius_m + clearance_m_;
    inflated_radius_sq_.push_back(r * r);
  }
}

bool CollisionChecker::is_free(const Eigen::Vector2d& p) const {
  if (!map_.bounds.contains(p, clearance_m_)) return false;
  for (std::size_t i = 0; i < map_.obstacles.size(); ++i) {
    if ((p - map_.obstacles[i].center).squaredNorm() < inflated_radius_sq_[i]) return false;
  }
  // The grid's clearance is a lower bound: a point judged free is free.
  return !map_.grid || map_.grid->clearance_m(p) >= clearance_m_;
}

bool CollisionChecker::is_free(std::span<const geometry::Pose2> trajectory) const {
  for (const geometry::Pose2& pose : trajectory) {
    if (!is_free(pose.position())) return false;
  }
  return true;
}

}  // namespace conav::planning
