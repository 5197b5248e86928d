#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

namespace conav::geometry {

/// A circular obstacle in the map frame (metres).
struct Circle {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius_m = 0.0;
};

/// An axis-aligned rectangle in the map frame (metres): the region the robot may use.
struct Bounds {
  double x_min = 0.0;
  double y_min = 0.0;
  double x_max = 0.0;
  double y_max = 0.0;

  double width_m() const { return x_max - x_min; }
  double height_m() const { return y_max - y_min; }
  /// True when `p` lies inside the rectangle shrunk by `margin_m` on every side.
  bool contains(const Eigen::Vector2d& p, double margin_m = 0.0) const {
    return p.x() >= x_min + margin_m && p.x() <= x_max - margin_m && p.y() >= y_min + margin_m &&
           p.y() <= y_max - margin_m;
  }
};

class DistanceField;  // distance_field.h

/// What the planner knows of the world: bounds, circular obstacles and, from a SLAM map, an
/// occupancy grid with its distance field (shared: every copy of a map, and every session and
/// tree on it, uses the one field built when the map was made).
struct Map {
  Bounds bounds;
  std::vector<Circle> obstacles;
  std::shared_ptr<const DistanceField> grid = nullptr;  ///< Null: circles only.
};

/// Checks that a map can be used: finite numbers, a non-empty, non-inverted rectangle,
/// positive radii.
/// @throws std::invalid_argument naming the problem and the offending values.
void validate_map(const Map& map);

/// Distance in metres from `p` to the nearest obstacle's boundary (negative inside one), the
/// grid's blocking cells counted (DistanceField::clearance_m, a lower bound); +infinity when
/// the map has no obstacles. The bounds are not obstacles here.
double obstacle_clearance_m(const Map& map, const Eigen::Vector2d& p);

/// Distance in metres from `p` to the nearest side of the bounds (negative outside).
double bounds_clearance_m(const Bounds& bounds, const Eigen::Vector2d& p);

}  // namespace conav::geometry
