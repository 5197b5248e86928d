#include "server/core/sensing/scan_simulator.h"

#include <cmath>
#include <limits>
#include <numbers>

namespace conav::sensing {
namespace {

/// The distance along the unit ray (o, d) to circle c, or +infinity.
double ray_circle(const Eigen::Vector2d& o, const Eigen::Vector2d& d, const geometry::Circle& c) {
  const Eigen::Vector2d m = o - c.center;
  const double b = m.dot(d);
  const double disc = b * b - (m.squaredNorm() - c.radius_m * c.radius_m);
  if (disc < 0.0) return std::numeric_limits<double>::infinity();
  const double t = -b - std::sqrt(disc);
  return t >= 0.0 ? t : std::numeric_limits<double>::infinity();
}

/// The distance along the ray to the walls of the room, from inside it.
double ray_walls(const Eigen::Vector2d& o, const Eigen::Vector2d& d, const geometry::Bounds& b) {
  double t = std::numeric_limits<double>::infinity();
  if (d.x() > 0) t = std::min(t, (b.x_max - o.x()) / d.x());
  if (d.x() < 0) t = std::min(t, (b.x_min - o.x()) / d.x());
  if (d.y() > 0) t = std::min(t, (b.y_max - o.y()) / d.y());
  if (d.y() < 0) t = std::min(t, (b.y_min - o.y()) / d.y());
  return t >= 0.0 ? t : std::numeric_limits<double>::infinity();
}

}  // namespace

LaserScan simulate_scan(std::span<const geometry::Circle> circles, const geometry::Bounds& walls,
                        const geometry::Pose2& laser, const LaserModel& model,
                        std::mt19937_64& rng) {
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
    if (model.range_noise_m > 0.0) t += noise(rng);
    s.ranges_m[i] =
        t < model.range_max_m ? static_cast<float>(t) : std::numeric_limits<float>::infinity();
  }
  return s;
}

}  // namespace conav::sensing
