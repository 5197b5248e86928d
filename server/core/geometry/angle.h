#pragma once

#include <cmath>
#include <numbers>

namespace conav::geometry {

/// Wraps an angle to (-pi, pi]. Radians in, radians out.
inline double wrap_angle(double angle_rad) {
  double a = std::remainder(angle_rad, 2.0 * std::numbers::pi);  // [-pi, pi]
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

}  // namespace conav::geometry
