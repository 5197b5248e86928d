#pragma once

#include <span>
#include <string_view>

#include <Eigen/Core>

#include "server/core/guidance/cbf_filter.h"
#include "server/core/guidance/guidance.h"

namespace conav::sim {

enum class PilotKind {
  kAgreeable,    ///< Follows the force: u_ref' = F (seed eq. (10)).
  kDisagreeing,  ///< Follows it except around obstacles only it sees (seed Fig. 6c).
};

std::string_view to_string(PilotKind kind);
/// @throws std::invalid_argument for a name other than "agreeable" or "disagreeing".
PilotKind parse_pilot_kind(std::string_view name);

/// The virtual pilot's command u_ref (m/s, map frame), starting at 0 (seed §IV-A).
///
/// Algorithm 1's line 8 (F = 0 while u_ref = 0) models a pilot who brakes; the virtual pilot
/// never brakes, so it follows the disagreement k_f (u_target - u_ref) (GuidanceOutput::
/// raw_force_n), which equals F whenever u_ref != 0. Otherwise eq. (10) with line 8 would hold
/// it at its start forever, since the seed starts it at u_ref = 0.
///
/// The disagreeing pilot adds a push of its own: it passes the guidance's u_cbf through a
/// CBF of its own around the obstacles only it can see (with a wide buffer), and steers to
/// that: u_ref' = F + k_f (u_own - u_cbf).
class VirtualPilot {
 public:
  /// `own_d_safe_m2` is the disagreeing pilot's buffer; `k_f` the guidance's force gain.
  VirtualPilot(PilotKind kind, double k_f, const guidance::CbfParams& guidance_cbf,
               double own_d_safe_m2);

  const Eigen::Vector2d& command() const { return u_ref_; }

  /// Advances u_ref by one Euler step of length dt_s.
  void update(const guidance::GuidanceOutput& out, const Eigen::Vector2d& x,
              std::span<const guidance::MovingCircle> seen_only_by_pilot, double dt_s);

 private:
  PilotKind kind_;
  double k_f_;
  guidance::CbfFilter own_;
  Eigen::Vector2d u_ref_ = Eigen::Vector2d::Zero();
};

}  // namespace conav::sim
