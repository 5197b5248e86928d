#pragma once

#include <cmath>

#include <Eigen/Core>

namespace conav::sim {

/// A circle moving as x' = v_dyn sin(psi t) from x(0) = start (seed §IV-A), so
/// x(t) = start + v_dyn (1 - cos(psi t)) / psi: it swings between `start` and
/// start + 2 v_dyn / psi with period 2 pi / psi.
struct DynamicObstacle {
  Eigen::Vector2d start_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d v_dyn_mps = Eigen::Vector2d::Zero();
  double psi_radps = 1.0;
  double radius_m = 0.0;

  Eigen::Vector2d position(double t_s) const {
    return start_m + v_dyn_mps * ((1.0 - std::cos(psi_radps * t_s)) / psi_radps);
  }
  Eigen::Vector2d velocity(double t_s) const { return v_dyn_mps * std::sin(psi_radps * t_s); }
  /// The far end of the swing.
  Eigen::Vector2d swing_end() const { return start_m + v_dyn_mps * (2.0 / psi_radps); }
};

}  // namespace conav::sim
