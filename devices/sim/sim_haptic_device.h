#pragma once

#include <mutex>

#include "devices/api/haptic_device.h"
#include "devices/api/sample_signal.h"

namespace conav::devices {

/// A stylus held by a virtual agreeable pilot who lets it yield to the rendered force: forward
/// as x' = c_x F_x (the device-space form of seed eq. (10)), sideways as
/// y' = c_y F_y - y / relax (a hand that relaxes the turn toward the centre: without it the
/// turn would integrate the heading error twice and the robot would weave), inside the
/// workspace. Each step() is one sample of the device's servo loop. It starts pushed forward by
/// `engage_m`: at a centred stylus the guidance renders no force (Algorithm 1, line 8), so a pilot
/// who never moved it would never start. Time advances through step().
class SimHapticDevice final : public HapticDevice {
 public:
  struct Params {
    double forward_compliance = 0.02;  ///< c_x: stylus speed per newton (m/s per N).
    double lateral_compliance = 0.1;   ///< c_y.
    double lateral_relax_s = 0.3;      ///< relax.
    double workspace_m = 0.08;         ///< |x|, |y| limit.
    double engage_m = 0.03;            ///< Initial forward push.
  };
  explicit SimHapticDevice(Params params);

  std::optional<StylusSample> latest_sample() override;
  std::optional<StylusSample> wait_for_sample(std::chrono::steady_clock::time_point after,
                                              std::chrono::milliseconds timeout) override;
  void command_force(const Eigen::Vector3d& force_n) override;

  void step(double dt_s, std::chrono::steady_clock::time_point now);
  Eigen::Vector3d rendered_force() const;
  /// The pilot lets go: the stylus returns to its centre and stays there.
  void release();

 private:
  const Params params_;
  mutable std::mutex mutex_;
  StylusSample sample_;
  Eigen::Vector3d force_ = Eigen::Vector3d::Zero();
  bool released_ = false;
  SampleSignal signal_;  ///< Each step's sample, for wait_for_sample.
};

}  // namespace conav::devices
