#include "server/core/geometry/scenario.h"

#include "server/core/geometry/distance_field.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace conav::geometry {
namespace {

void validate_pose(const Map& map, const Pose2& pose, const char* which, double clearance_m) {
  std::ostringstream s;
  s << which << " pose (" << pose.x << ", " << pose.y << ", " << pose.theta << ") ";
  if (!pose.is_finite()) {
    s << "has a non-finite value";
    throw std::invalid_argument(s.str());
  }
  const Eigen::Vector2d p = pose.position();
  if (!map.bounds.contains(p, clearance_m)) {
    const Bounds& b = map.bounds;
    s << "is outside the bounds [" << b.x_min << ", " << b.y_min << ", " << b.x_max << ", "
      << b.y_max << "] shrunk by the clearance " << clearance_m << " m";
    throw std::invalid_argument(s.str());
  }
  for (std::size_t i = 0; i < map.obstacles.size(); ++i) {
    const Circle& c = map.obstacles[i];
    const double gap = (p - c.center).norm() - c.radius_m;
    if (gap < clearance_m) {
      s << "is " << gap << " m from obstacle " << i << " at (" << c.center.x() << ", "
        << c.center.y() << ") r=" << c.radius_m << "; it needs at least the clearance "
        << clearance_m << " m";
      throw std::invalid_argument(s.str());
    }
  }
  if (map.grid) {
    const double gap = map.grid->clearance_m(p);
    if (gap < clearance_m) {
      s << "is " << gap << " m from the grid's nearest blocking (occupied or unknown) cell; it "
        << "needs at least the clearance " << clearance_m << " m";
      throw std::invalid_argument(s.str());
    }
  }
}

Circle circle(double x, double y, double r) { return Circle{Eigen::Vector2d(x, y), r}; }

Scenario make_default() {
  Scenario s;
  s.name = "default";
  s.map.bounds = {0.0, 0.0, 10.0, 10.0};
  // Three staggered rows of three, so every route from left to right has to weave.
  s.map.obstacles = {
      circle(3.0, 5.2, 0.7), circle(5.0, 4.5, 0.6), circle(7.0, 5.4, 0.7),
      circle(2.5, 2.5, 0.6), circle(5.0, 2.2, 0.7), circle(7.5, 2.8, 0.6),
      circle(2.8, 7.6, 0.6), circle(5.2, 7.2, 0.7), circle(7.4, 7.8, 0.6),
  };
  s.start = {1.0, 5.0, 0.0};
  s.goal = {9.0, 5.0, 0.0};
  return s;
}

Scenario make_trap() {
  Scenario s;
  s.name = "trap";
  s.map.bounds = {0.0, 0.0, 10.0, 10.0};
  // A cup open toward the start: a back wall at x = 6.2 and two arms toward x = 4.8. The
  // circles overlap, so nothing fits between them; the straight line start -> goal runs
  // into the back wall from inside the cup.
  s.map.obstacles = {
      circle(6.2, 3.6, 0.45), circle(6.2, 4.3, 0.45), circle(6.2, 5.0, 0.45),
      circle(6.2, 5.7, 0.45), circle(6.2, 6.4, 0.45), circle(5.5, 3.6, 0.45),
      circle(4.8, 3.6, 0.45), circle(5.5, 6.4, 0.45), circle(4.8, 6.4, 0.45),
  };
  s.start = {1.5, 5.0, 0.0};
  s.goal = {9.0, 5.0, 0.0};
  return s;
}

}  // namespace

void validate_scenario(const Scenario& scenario, double clearance_m) {
  if (!std::isfinite(clearance_m) || clearance_m < 0.0) {
    std::ostringstream s;
    s << "clearance must be a finite, non-negative distance, got " << clearance_m;
    throw std::invalid_argument(s.str());
  }
  validate_map(scenario.map);
  validate_pose(scenario.map, scenario.start, "start", clearance_m);
  validate_pose(scenario.map, scenario.goal, "goal", clearance_m);
}

std::vector<std::string> builtin_scenario_names() { return {"default", "trap"}; }

Scenario builtin_scenario(std::string_view name) {
  if (name == "default") return make_default();
  if (name == "trap") return make_trap();
  std::ostringstream s;
  s << "unknown scenario '" << name << "'; built-in scenarios are:";
  for (const std::string& n : builtin_scenario_names()) s << ' ' << n;
  throw std::invalid_argument(s.str());
}

}  // namespace conav::geometry
