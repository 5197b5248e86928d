#include "devices/sim/sim_robot_base.h"

#include <algorithm>
#include <cmath>

#include "server/core/geometry/angle.h"

namespace conav::devices {

SimRobotBase::SimRobotBase(const geometry::Pose2& start_in_odom, Limits limits) : limits_(limits) {
  odom_.pose = start_in_odom;
  odom_.stamp = std::chrono::steady_clock::now();
}

std::optional<Odometry> SimRobotBase::latest_odometry() {
  const std::lock_guard lock(mutex_);
  return odom_;
}

void SimRobotBase::command_twist(double speed_mps, double yaw_rate_radps) {
  const std::lock_guard lock(mutex_);
  // A non-finite command is a stop, never a motion.
  cmd_v_ = std::isfinite(speed_mps)
               ? std::clamp(speed_mps, -limits_.max_speed_mps, limits_.max_speed_mps)
               : 0.0;
  cmd_w_ = std::isfinite(yaw_rate_radps)
               ? std::clamp(yaw_rate_radps, -limits_.max_yaw_rate_radps, limits_.max_yaw_rate_radps)
               : 0.0;
}

void SimRobotBase::step(double dt_s, DeviceTime now) {
  const std::lock_guard lock(mutex_);
  geometry::Pose2& p = odom_.pose;
  const double turn = cmd_w_ * dt_s;
  const double s = cmd_v_ * dt_s;
  const double chord = std::abs(turn) < 1e-9 ? s : s * std::sin(0.5 * turn) / (0.5 * turn);
  p.x += chord * std::cos(p.theta + 0.5 * turn);
  p.y += chord * std::sin(p.theta + 0.5 * turn);
  p.theta = geometry::wrap_angle(p.theta + turn);
  odom_.speed_mps = cmd_v_;
  odom_.yaw_rate_radps = cmd_w_;
  odom_.stamp = now;
}

std::pair<double, double> SimRobotBase::commanded() const {
  const std::lock_guard lock(mutex_);
  return {cmd_v_, cmd_w_};
}

}  // namespace conav::devices
