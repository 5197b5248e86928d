#pragma once

#include <mutex>

#include "devices/api/robot_base.h"

namespace conav::devices {

/// A unicycle base with speed limits: x' = v cos(theta), y' = v sin(theta), theta' = omega,
/// commands clamped to +-max. Time advances only through step(), so tests and the standalone
/// simulator choose the clock.
class SimRobotBase final : public RobotBase {
 public:
  struct Limits {
    double max_speed_mps = 1.0;
    double max_yaw_rate_radps = 2.5;
  };
  SimRobotBase(const geometry::Pose2& start_in_odom, Limits limits);

  std::optional<Odometry> latest_odometry() override;
  void command_twist(double speed_mps, double yaw_rate_radps) override;

  /// Integrates the commanded twist for dt_s (exact arcs) and stamps the odometry `now`.
  void step(double dt_s, DeviceTime now);
  /// The last commanded twist, after clamping (for tests and logs).
  std::pair<double, double> commanded() const;

 private:
  const Limits limits_;
  mutable std::mutex mutex_;
  Odometry odom_;
  double cmd_v_ = 0.0;
  double cmd_w_ = 0.0;
};

}  // namespace conav::devices
