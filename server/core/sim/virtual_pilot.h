#pragma once

#include <span>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "server/core/guidance/cbf_filter.h"
#include "server/core/guidance/guidance.h"

namespace conav::sim {

enum class PilotKind {
  kAgreeable,    ///< Follows the force: u_ref' = F (seed eq. (10)).
  kDisagreeing,  ///< Follows it except around obstacles only it sees (seed Fig. 6c).
  kAdversarial,  ///< Ignores the force and steers at the nearest obstacle at full speed.
};

std::string_view to_string(PilotKind kind);
/// @throws std::invalid_argument for a name other than "agreeable", "disagreeing" or
///   "adversarial".
PilotKind parse_pilot_kind(std::string_view name);

/// The virtual pilot's command u_ref (m/s, map frame), starting at 0 (seed §IV-A).
///
/// Algorithm 1's line 8 (F = 0 while u_ref = 0) models a pilot who brakes; the virtual pilot
/// never brakes, so it follows the disagreement k_f (u_target - u_ref) (GuidanceOutput::
/// raw_force_n), which equals F whenever u_ref != 0. Otherwise eq. (10) with line 8 would hold
/// it at its start forever, since the seed starts it at u_ref = 0.
///
/// The disagreeing pilot adds a push of its own around obstacles only it can see: as it
/// nears one it steers round it, adding to the guidance's u_cbf a push tangent to the
/// obstacle (on the side it picks when it first notices it, and keeps), then filters that
/// through a CBF of its own with a wide buffer: u_ref' = F + k_f (u_own - u_cbf). A barrier
/// alone would only stop it at the buffer's edge, still pulled straight at the obstacle and
/// never far enough from the path to be offered another one. Stuck (under 0.15 m/s for 3 s)
/// while going round, it tries the other side, as a person would.
///
/// The adversarial pilot ignores the force: its u_ref tracks full speed toward the nearest
/// obstacle it sees (by surface distance), at the agreeable pilot's rate k_f. It is what the
/// safety shield is tested against.
class VirtualPilot {
 public:
  /// `own_d_safe_m2` is the disagreeing pilot's buffer; `k_f` the guidance's force gain.
  VirtualPilot(PilotKind kind, double k_f, const guidance::CbfParams& guidance_cbf,
               double own_d_safe_m2);

  const Eigen::Vector2d& command() const { return u_ref_; }

  /// Advances u_ref by one Euler step of length dt_s. `known` are the obstacles the CBF
  /// sees; the pilot sees those too, and `seen_only_by_pilot`.
  void update(const guidance::GuidanceOutput& out, const Eigen::Vector2d& x,
              std::span<const guidance::MovingCircle> known,
              std::span<const guidance::MovingCircle> seen_only_by_pilot, double dt_s);

  /// The disagreeing pilot's own push beyond the force, k_f (u_own - u_cbf) (zero while no
  /// obstacle only it sees is near; always zero for the other pilots). Advances its detour
  /// state by dt_s (`speed_mps`, how fast it is going, tells it when it is stuck): call it
  /// once per step.
  Eigen::Vector2d detour_push(const guidance::GuidanceOutput& out, const Eigen::Vector2d& x,
                              std::span<const guidance::MovingCircle> known,
                              std::span<const guidance::MovingCircle> seen_only_by_pilot,
                              double speed_mps, double dt_s);

  /// The unit direction from x to the nearest of all the obstacles (by surface distance);
  /// zero without any.
  static Eigen::Vector2d toward_nearest(const Eigen::Vector2d& x,
                                        std::span<const guidance::MovingCircle> known,
                                        std::span<const guidance::MovingCircle> others);

 private:
  PilotKind kind_;
  double k_f_;
  double max_speed_mps_;
  /// The guidance's CBF, over everything the pilot sees: the known obstacles as they are,
  /// the others with radii grown so that its buffer there is own_d_safe_m2.
  guidance::CbfFilter own_;
  double extra_radius_sq_m2_;
  std::vector<guidance::MovingCircle> seen_;  ///< Scratch, reused every step.
  double detour_sign_ = 0.0;  ///< +1 counter-clockwise, -1 clockwise, 0 while nothing is near.
  double stuck_s_ = 0.0;      ///< How long it has barely moved while going round.
  Eigen::Vector2d u_ref_ = Eigen::Vector2d::Zero();
};

}  // namespace conav::sim
