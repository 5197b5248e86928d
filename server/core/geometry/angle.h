#pragma once

#include <cmath>
#include <numbers>

namespace conav::geometry {

/// Wraps an angle to (-pi, pi]. Radians in, radians out.
///
/// Bit for bit what std::remainder(a, 2 pi) (then -pi -> pi) gives, which the planner's trees
/// depend on, but without calling it for the angles met almost always: glibc's remainder is
/// exact and slow (it was 14 % of a study's time). In (-pi, pi] remainder returns `a`
/// itself; in (pi, 2 pi] its quotient rounds to 1 and a - 2 pi is exact (Sterbenz: a is within
/// a factor 2 of 2 pi), in (-2 pi, -pi) likewise with -1 (at -2 pi remainder gives -0, so it takes
/// the slow path). So differences of two wrapped angles never reach the slow path.
inline double wrap_angle(double angle_rad) {
  constexpr double kPi = std::numbers::pi;
  constexpr double kTwoPi = 2.0 * std::numbers::pi;  // Exactly twice kPi.
  if (angle_rad > -kPi && angle_rad <= kPi) return angle_rad;
  if (angle_rad > kPi && angle_rad <= kTwoPi) return angle_rad - kTwoPi;
  if (angle_rad > -kTwoPi && angle_rad < -kPi) return angle_rad + kTwoPi;
  const double a = std::remainder(angle_rad, kTwoPi);  // [-pi, pi]
  return a <= -kPi ? a + kTwoPi : a;
}

}  // namespace conav::geometry
