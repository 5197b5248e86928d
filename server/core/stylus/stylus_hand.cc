#include "server/core/stylus/stylus_hand.h"

#include <algorithm>

namespace conav::stylus {
namespace {

void clamp_to_workspace(Eigen::Vector3d& p, double workspace_m) {
  for (int i = 0; i < 2; ++i) p[i] = std::clamp(p[i], -workspace_m, workspace_m);
}

}  // namespace

void StylusHand::step(Eigen::Vector3d& p, const Eigen::Vector3d& force_n, double dt_s) const {
  const Eigen::Vector3d f = force_n.allFinite() ? force_n : Eigen::Vector3d::Zero();
  p.x() += dt_s * forward_compliance * f.x();
  if (reengage_s > 0.0 && f.isZero(0.0) && p.x() < engage_m) {
    p.x() += std::min(dt_s / reengage_s, 1.0) * (engage_m - p.x());
  }
  p.y() += dt_s * (lateral_compliance * f.y() - p.y() / lateral_relax_s);
  clamp_to_workspace(p, workspace_m);
}

void StylusHand::steer_to(Eigen::Vector3d& p, const Eigen::Vector3d& target_m,
                          double time_constant_s, double dt_s) const {
  const double a = std::clamp(dt_s / time_constant_s, 0.0, 1.0);
  p += a * (target_m - p);
  clamp_to_workspace(p, workspace_m);
}

}  // namespace conav::stylus
