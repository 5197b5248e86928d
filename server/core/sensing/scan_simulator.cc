#include "server/core/sensing/scan_simulator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace conav::sensing {

double ray_circle(const Eigen::Vector2d& o, const Eigen::Vector2d& d, const geometry::Circle& c) {
  const Eigen::Vector2d m = o - c.center;
  const double b = m.dot(d);
  const double disc = b * b - (m.squaredNorm() - c.radius_m * c.radius_m);
  if (disc < 0.0) return std::numeric_limits<double>::infinity();
  const double t = -b - std::sqrt(disc);
  return t >= 0.0 ? t : std::numeric_limits<double>::infinity();
}

double ray_walls(const Eigen::Vector2d& o, const Eigen::Vector2d& d, const geometry::Bounds& b) {
  double t = std::numeric_limits<double>::infinity();
  if (d.x() > 0) t = std::min(t, (b.x_max - o.x()) / d.x());
  if (d.x() < 0) t = std::min(t, (b.x_min - o.x()) / d.x());
  if (d.y() > 0) t = std::min(t, (b.y_max - o.y()) / d.y());
  if (d.y() < 0) t = std::min(t, (b.y_min - o.y()) / d.y());
  return t >= 0.0 ? t : std::numeric_limits<double>::infinity();
}

double ray_grid(const geometry::OccupancyGrid& grid, const Eigen::Vector2d& o,
                const Eigen::Vector2d& d, double max_m) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double res = grid.resolution_m;
  // In the grid's frame, in cells.
  const Eigen::Vector2d q = grid.to_grid(o) / res;
  const double c = std::cos(grid.origin.theta), s = std::sin(grid.origin.theta);
  const Eigen::Vector2d v(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  long ix = static_cast<long>(std::floor(q.x())), iy = static_cast<long>(std::floor(q.y()));
  const long step_x = v.x() > 0 ? 1 : -1, step_y = v.y() > 0 ? 1 : -1;
  // Distances (in cells, along the ray) to the next column and row boundary, and between them.
  const double delta_x = v.x() != 0.0 ? std::abs(1.0 / v.x()) : kInf;
  const double delta_y = v.y() != 0.0 ? std::abs(1.0 / v.y()) : kInf;
  double next_x = v.x() > 0   ? (ix + 1 - q.x()) * delta_x
                  : v.x() < 0 ? (q.x() - ix) * delta_x
                              : kInf;
  double next_y = v.y() > 0   ? (iy + 1 - q.y()) * delta_y
                  : v.y() < 0 ? (q.y() - iy) * delta_y
                              : kInf;
  const double max_cells = max_m / res;
  double t = 0.0;
  while (t <= max_cells) {
    if (ix >= 0 && iy >= 0 && ix < static_cast<long>(grid.width) &&
        iy < static_cast<long>(grid.height) &&
        grid.blocks(grid.cells[grid.index(static_cast<std::uint32_t>(ix),
                                          static_cast<std::uint32_t>(iy))])) {
      return t * res;
    }
    if (next_x < next_y) {
      t = next_x;
      next_x += delta_x;
      ix += step_x;
    } else {
      t = next_y;
      next_y += delta_y;
      iy += step_y;
    }
  }
  return kInf;
}

LaserScan simulate_scan(std::span<const geometry::Circle> circles, const geometry::Bounds& walls,
                        const geometry::Pose2& laser, const LaserModel& model, std::mt19937_64& rng,
                        const geometry::OccupancyGrid* grid) {
  LaserScan s;
  s.angle_min_rad = -std::numbers::pi;
  s.angle_increment_rad = 2.0 * std::numbers::pi / static_cast<double>(model.beams);
  s.range_min_m = model.range_min_m;
  s.range_max_m = model.range_max_m;
  s.ranges_m.resize(model.beams);
  std::normal_distribution<double> noise(0.0, model.range_noise_m);
  const Eigen::Vector2d o = laser.position();
  for (std::size_t i = 0; i < model.beams; ++i) {
    const double a = laser.theta + s.angle_min_rad + static_cast<double>(i) * s.angle_increment_rad;
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    double t = ray_walls(o, d, walls);
    for (const geometry::Circle& c : circles) t = std::min(t, ray_circle(o, d, c));
    if (grid != nullptr) t = std::min(t, ray_grid(*grid, o, d, std::min(t, model.range_max_m)));
    if (model.range_noise_m > 0.0) t += noise(rng);
    s.ranges_m[i] =
        t < model.range_max_m ? static_cast<float>(t) : std::numeric_limits<float>::infinity();
  }
  return s;
}

}  // namespace conav::sensing
