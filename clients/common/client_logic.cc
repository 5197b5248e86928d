#include "clients/common/client_logic.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "server/core/geometry/angle.h"

namespace conav::clients {
double force_scale(std::optional<Clock::time_point> last_reply, Clock::time_point now,
                   std::chrono::milliseconds stale_after, std::chrono::milliseconds ramp) {
  if (!last_reply) return 0.0;
  const auto age = now - *last_reply;
  if (age <= stale_after) return 1.0;
  if (ramp.count() <= 0) return 0.0;
  const double into = std::chrono::duration<double>(age - stale_after).count() /
                      std::chrono::duration<double>(ramp).count();
  return std::clamp(1.0 - into, 0.0, 1.0);
}

void Deadman::on_command(double speed_mps, double yaw_rate_radps, Clock::time_point now) {
  v_ = speed_mps;
  w_ = yaw_rate_radps;
  last_ = now;
}

Deadman::Twist Deadman::current(Clock::time_point now) const {
  if (!last_ || now - *last_ > timeout_) return {};
  return {v_, w_, false};
}

geometry::Pose2 odom_to_map(const geometry::Pose2& origin, const geometry::Pose2& p) {
  return geometry::compose(origin, p);
}

}  // namespace conav::clients
