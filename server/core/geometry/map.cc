#include "server/core/geometry/map.h"

#include "server/core/geometry/distance_field.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace conav::geometry {
namespace {

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("map: " + what); }

}  // namespace

void validate_map(const Map& map) {
  const Bounds& b = map.bounds;
  for (double v : {b.x_min, b.y_min, b.x_max, b.y_max}) {
    if (!std::isfinite(v)) {
      std::ostringstream s;
      s << "bounds must be finite numbers, got [" << b.x_min << ", " << b.y_min << ", " << b.x_max
        << ", " << b.y_max << "]";
      fail(s.str());
    }
  }
  if (!(b.x_max > b.x_min) || !(b.y_max > b.y_min)) {
    std::ostringstream s;
    s << "bounds are empty or inverted: need x_min < x_max and y_min < y_max, got x [" << b.x_min
      << ", " << b.x_max << "], y [" << b.y_min << ", " << b.y_max << "]";
    fail(s.str());
  }
  for (std::size_t i = 0; i < map.obstacles.size(); ++i) {
    const Circle& c = map.obstacles[i];
    if (!std::isfinite(c.center.x()) || !std::isfinite(c.center.y()) ||
        !std::isfinite(c.radius_m)) {
      std::ostringstream s;
      s << "obstacle " << i << " has a non-finite value: x=" << c.center.x()
        << " y=" << c.center.y() << " r=" << c.radius_m;
      fail(s.str());
    }
    if (!(c.radius_m > 0.0)) {
      std::ostringstream s;
      s << "obstacle " << i << " at (" << c.center.x() << ", " << c.center.y() << ") has radius "
        << c.radius_m << " m; radii must be positive";
      fail(s.str());
    }
  }
}

double obstacle_clearance_m(const Map& map, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Circle& c : map.obstacles) best = std::min(best, (p - c.center).norm() - c.radius_m);
  if (map.grid) best = std::min(best, map.grid->clearance_m(p));
  return best;
}

double bounds_clearance_m(const Bounds& b, const Eigen::Vector2d& p) {
  return std::min({p.x() - b.x_min, b.x_max - p.x(), p.y() - b.y_min, b.y_max - p.y()});
}

}  // namespace conav::geometry
