#pragma once

#include <mutex>
#include <optional>

#include "devices/api/haptic_device.h"
#include "devices/api/sample_signal.h"
#include "server/core/stylus/stylus_hand.h"

namespace conav::devices {

/// A stylus held by a virtual agreeable pilot's hand (stylus::StylusHand, the model the
/// unicycle study uses too) that lets it yield to the rendered force. Each step() is one sample
/// of the device's servo loop. Time advances through step().
class SimHapticDevice final : public HapticDevice {
 public:
  using Params = stylus::StylusHand;
  explicit SimHapticDevice(Params params);

  std::optional<StylusSample> latest_sample() override;
  std::optional<StylusSample> wait_for_sample(std::chrono::steady_clock::time_point after,
                                              std::chrono::milliseconds timeout) override;
  void command_force(const Eigen::Vector3d& force_n) override;

  void step(double dt_s, std::chrono::steady_clock::time_point now);
  Eigen::Vector3d rendered_force() const;
  /// The pilot lets go: the stylus returns to its centre and stays there.
  void release();
  /// The pilot wants another way: from now the hand moves the stylus toward `target_m`
  /// (time constant 0.1 s) whatever the force, until yield_to_force().
  void steer(const Eigen::Vector3d& target_m);
  void yield_to_force();

 private:
  const Params params_;
  mutable std::mutex mutex_;
  StylusSample sample_;
  Eigen::Vector3d force_ = Eigen::Vector3d::Zero();
  bool released_ = false;
  std::optional<Eigen::Vector3d> steer_to_;
  SampleSignal signal_;  ///< Each step's sample, for wait_for_sample.
};

}  // namespace conav::devices
