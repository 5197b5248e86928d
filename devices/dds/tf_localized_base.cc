#include "devices/dds/tf_localized_base.h"

namespace conav::devices::dds {

TfLocalizedBase::TfLocalizedBase(std::unique_ptr<RobotBase> base, std::unique_ptr<DdsTfListener> tf,
                                 std::chrono::milliseconds map_timeout,
                                 std::function<void(double, double)> on_relocalized)
    : base_(std::move(base)),
      tf_(std::move(tf)),
      map_timeout_(map_timeout),
      on_relocalized_(std::move(on_relocalized)) {}

std::optional<Odometry> TfLocalizedBase::latest_odometry() {
  const std::optional<TimedTransform> map_odom = tf_->map_odom();
  {
    const std::lock_guard lock(mutex_);
    // A new map -> odom far from the last: localization has moved the robot (it fights no
    // one here; the pose simply jumps, and the guidance takes it from there).
    if (map_odom && last_map_odom_ && map_odom->received != last_map_odom_->received) {
      const auto [m, rad] = transform_jump(last_map_odom_->pose, map_odom->pose);
      if (m > kJumpM || rad > kJumpRad) {
        ++relocalizations_;
        if (on_relocalized_) on_relocalized_(m, rad);
      }
    }
    if (map_odom) last_map_odom_ = map_odom;
  }
  std::optional<Odometry> odom = localized(map_odom, tf_->odom_base(), base_->latest_odometry(),
                                           std::chrono::steady_clock::now(), map_timeout_);
  if (odom) odom->relocalizations = relocalizations_;
  return odom;
}

}  // namespace conav::devices::dds
