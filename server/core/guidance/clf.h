#pragma once

#include <Eigen/Core>

namespace conav::guidance {

/// The min-norm CLF control of seed eq. (5)-(6) for the point robot x' = u, with
/// V(x) = |x - x_tg|^2. The QP  min 1/2 |u|^2  s.t.  2 (x - x_tg) . u + p V(x) <= 0  has the
/// closed form u = (p/2)(x_tg - x). With the input set U = {|u| <= max_speed} the same
/// direction is kept and the length saturated (then V decays at less than rate p).
/// Units: positions in m, p in 1/s, speeds in m/s. Returns 0 at the target.
Eigen::Vector2d clf_control(const Eigen::Vector2d& x, const Eigen::Vector2d& x_tg, double p,
                            double max_speed_mps);

}  // namespace conav::guidance
