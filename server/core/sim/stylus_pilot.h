#pragma once

#include <span>

#include <Eigen/Core>

#include "server/core/guidance/guidance.h"
#include "server/core/sim/unicycle.h"
#include "server/core/sim/virtual_pilot.h"
#include "server/core/stylus/stylus_hand.h"
#include "server/core/stylus/stylus_mapping.h"

namespace conav::sim {

/// A virtual pilot acting in device space, the loop the hardware runs: a hand on the stylus
/// (stylus::StylusHand, the model conav-sim-haptic uses) whose position becomes the command
/// through the station's mapping (stylus::StylusMapping), and the force reaching the hand only
/// as F_v/F_omega on the stylus axes, bounded by the device.
///  - agreeable: the hand yields to the split of the disagreement k_f (u_target - u_ref) (as
///    VirtualPilot, it never brakes, so Algorithm 1's line 8 never holds it);
///  - disagreeing: the same, plus VirtualPilot's own detour push, split the same way;
///  - adversarial: the hand ignores the force and steers the robot at the nearest obstacle at
///    full stylus deflection.
class StylusPilot {
 public:
  StylusPilot(PilotKind kind, const guidance::GuidanceParams& guidance, double own_d_safe_m2,
              const stylus::StylusHand& hand, const stylus::StylusMapping& mapping);

  stylus::StylusMapping::Command command() const { return mapping_.to_command(stylus_m_); }

  /// One step of length dt_s after the guidance step `out`, which was given `u_ref_mps`.
  void update(const guidance::GuidanceOutput& out, const Eigen::Vector2d& u_ref_mps,
              const UnicycleState& robot, std::span<const guidance::MovingCircle> known,
              std::span<const guidance::MovingCircle> seen_only_by_pilot, double dt_s);

 private:
  PilotKind kind_;
  double k_f_;
  VirtualPilot detour_;  ///< Only its detour push is used.
  stylus::StylusHand hand_;
  stylus::StylusMapping mapping_;
  Eigen::Vector3d stylus_m_;
};

}  // namespace conav::sim
