#include "devices/sim/sim_haptic_device.h"

namespace conav::devices {

SimHapticDevice::SimHapticDevice(Params params) : params_(params) {
  sample_.position_m = params_.initial_position();
  sample_.stamp = std::chrono::steady_clock::now();
}

std::optional<StylusSample> SimHapticDevice::latest_sample() {
  const std::lock_guard lock(mutex_);
  return sample_;
}

void SimHapticDevice::command_force(const Eigen::Vector3d& force_n) {
  const std::lock_guard lock(mutex_);
  force_ = force_n.allFinite() ? force_n : Eigen::Vector3d::Zero();
}

void SimHapticDevice::step(double dt_s, std::chrono::steady_clock::time_point now) {
  const std::lock_guard lock(mutex_);
  if (released_) {
    sample_.position_m.setZero();
  } else if (steer_to_) {
    params_.steer_to(sample_.position_m, *steer_to_, 0.1, dt_s);
  } else {
    params_.step(sample_.position_m, force_, dt_s);
  }
  sample_.stamp = now;
  signal_.publish(sample_);
}

std::optional<StylusSample> SimHapticDevice::wait_for_sample(
    std::chrono::steady_clock::time_point after, std::chrono::milliseconds timeout) {
  return signal_.wait_newer(after, timeout);
}

Eigen::Vector3d SimHapticDevice::rendered_force() const {
  const std::lock_guard lock(mutex_);
  return force_;
}

void SimHapticDevice::steer(const Eigen::Vector3d& target_m) {
  const std::lock_guard lock(mutex_);
  steer_to_ = target_m;
}

void SimHapticDevice::yield_to_force() {
  const std::lock_guard lock(mutex_);
  steer_to_.reset();
}

void SimHapticDevice::release() {
  const std::lock_guard lock(mutex_);
  released_ = true;
}

}  // namespace conav::devices
