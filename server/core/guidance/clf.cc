#include "server/core/guidance/clf.h"

namespace conav::guidance {

Eigen::Vector2d clf_control(const Eigen::Vector2d& x, const Eigen::Vector2d& x_tg, double p,
                            double max_speed_mps) {
  Eigen::Vector2d u = 0.5 * p * (x_tg - x);
  const double speed = u.norm();
  if (speed > max_speed_mps) u *= max_speed_mps / speed;
  return u;
}

}  // namespace conav::guidance
