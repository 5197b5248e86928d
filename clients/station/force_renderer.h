#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <optional>

#include <Eigen/Core>

#include "clients/common/client_logic.h"
#include "clients/common/pilot_link.h"
#include "devices/api/haptic_device.h"

namespace conav::clients {

/// The station's force, one device sample at a time: the stylus's command now (the mapping),
/// the latest set-point's force for that command (guidance::force_at, the one function the
/// server's step uses too), F_v and F_omega each bounded by the set-point's max_force_n (the
/// server's guidance.max_force_n), the mapping's gain and the device's own limit, and the
/// whole faded to zero once the robot state behind the set-point is older than
/// max_setpoint_age (a ramp over `ramp`, never a jump: the stylus is in the pilot's hand).
class ForceRenderer {
 public:
  struct Options {
    StylusMapping mapping;
    std::chrono::milliseconds max_setpoint_age{500};
    std::chrono::milliseconds ramp{200};
  };
  explicit ForceRenderer(Options options) : options_(std::move(options)) {}

  struct Rendered {
    Eigen::Vector3d force_n = Eigen::Vector3d::Zero();  ///< To command, device frame.
    std::optional<double> setpoint_age_s;               ///< Nothing before the first reply.
    /// Set when the fade began (true) or ended (false) with this sample: said once each.
    std::optional<bool> fading_changed;
  };
  /// The force for a stylus at `stylus_m` now, from `current` (PilotLink::current()).
  Rendered render(const Eigen::Vector3d& stylus_m, const PilotLink::Current& current,
                  Clock::time_point now);

  const Options& options() const { return options_; }

 private:
  Options options_;
  bool fading_ = false;
};

/// The device's loop: renders on every stylus sample (a silent device keeps fading what it
/// holds, sampled every 50 ms) until `stop`, then commands zero force. `on_rendered` sees each
/// rendering with its sample and whether the sample was new (for the station's statistics and
/// its fade messages).
void run_force_loop(
    devices::HapticDevice& device, const PilotLink& link, ForceRenderer& renderer,
    const std::atomic<bool>& stop,
    const std::function<void(const ForceRenderer::Rendered&, const devices::StylusSample&,
                             bool fresh)>& on_rendered);

}  // namespace conav::clients
