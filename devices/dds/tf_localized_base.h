#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>

#include "devices/api/robot_base.h"
#include "devices/dds/dds_tf_listener.h"

namespace conav::devices::dds {

/// A base whose pose comes from TF localization instead of its odometry (conav-robot
/// --pose-source tf): latest_odometry() is map -> base_link (see localized()), in the map
/// frame, with the base's own speed and yaw rate; twists go to the base as they come. A jump
/// of map -> odom past 0.5 m or 0.5 rad between two transforms (a relocalization) is counted
/// and told to `on_relocalized(metres, radians)` once each.
class TfLocalizedBase final : public RobotBase {
 public:
  static constexpr double kJumpM = 0.5, kJumpRad = 0.5;

  TfLocalizedBase(std::unique_ptr<RobotBase> base, std::unique_ptr<DdsTfListener> tf,
                  std::chrono::milliseconds map_timeout,
                  std::function<void(double, double)> on_relocalized);

  std::optional<Odometry> latest_odometry() override;
  void command_twist(double speed_mps, double yaw_rate_radps) override {
    base_->command_twist(speed_mps, yaw_rate_radps);
  }
  const DdsTfListener& tf() const { return *tf_; }
  std::uint64_t relocalizations() const { return relocalizations_; }

 private:
  const std::unique_ptr<RobotBase> base_;
  const std::unique_ptr<DdsTfListener> tf_;
  const std::chrono::milliseconds map_timeout_;
  const std::function<void(double, double)> on_relocalized_;
  std::mutex mutex_;
  std::optional<TimedTransform> last_map_odom_;
  std::atomic<std::uint64_t> relocalizations_{0};
};

}  // namespace conav::devices::dds
