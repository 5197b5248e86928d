#include "server/session/force_limit.h"

#include <algorithm>
#include <cmath>

namespace conav::session {
namespace {

bool scale_to(Eigen::Vector2d& v, double max) {
  const double n = v.norm();
  if (n <= max) return false;
  v *= max / n;
  return true;
}

bool clamp_to(double& x, double max) {
  if (std::abs(x) <= max) return false;
  x = std::clamp(x, -max, max);
  return true;
}

}  // namespace

ForceBound bound_force(guidance::GuidanceOutput& o, double max_force_n) {
  ForceBound b;
  const bool finite = o.force_n.allFinite() && o.raw_force_n.allFinite() &&
                      std::isfinite(o.haptic.linear_n) && std::isfinite(o.haptic.angular_n) &&
                      o.u_clf_mps.allFinite() && o.u_cbf_mps.allFinite() &&
                      o.temp_goal_m.allFinite();
  if (!finite) {
    b.invalid = true;
    o.force_n.setZero();
    o.raw_force_n.setZero();
    o.haptic = {};
    o.u_clf_mps.setZero();
    o.u_cbf_mps.setZero();
    if (!o.temp_goal_m.allFinite()) o.temp_goal_m.setZero();
    return b;
  }
  b.limited |= scale_to(o.force_n, max_force_n);
  b.limited |= scale_to(o.raw_force_n, max_force_n);
  b.limited |= clamp_to(o.haptic.linear_n, max_force_n);
  b.limited |= clamp_to(o.haptic.angular_n, max_force_n);
  return b;
}

}  // namespace conav::session
