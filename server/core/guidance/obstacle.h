#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace conav::guidance {

/// An obstacle as the CBF sees it: a circle in the map frame (m) and its velocity (m/s;
/// zero for static obstacles).
struct MovingCircle {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius_m = 0.0;
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();
};

/// `out` = `obstacles` (their indices kept), then where each moving one will be 1 to `steps`
/// times `step_s` ahead at its velocity (static ones have none); `of`, when given, gets each
/// prediction's obstacle index. What a unicycle's QP keeps clear of (it cannot step aside).
/// Allocates nothing within the buffers' capacity.
inline void with_predictions(std::span<const MovingCircle> obstacles, std::size_t steps,
                             double step_s, std::vector<MovingCircle>& out,
                             std::vector<std::uint32_t>* of = nullptr) {
  out.assign(obstacles.begin(), obstacles.end());
  if (of != nullptr) of->clear();
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const MovingCircle& o = obstacles[i];
    if (o.velocity_mps.isZero(0.0)) continue;
    for (std::size_t k = 1; k <= steps; ++k) {
      MovingCircle ahead = o;
      ahead.center += (step_s * static_cast<double>(k)) * o.velocity_mps;
      out.push_back(ahead);
      if (of != nullptr) of->push_back(static_cast<std::uint32_t>(i));
    }
  }
}

}  // namespace conav::guidance
