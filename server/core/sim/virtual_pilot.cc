#include "server/core/sim/virtual_pilot.h"

#include <stdexcept>
#include <string>

namespace conav::sim {
namespace {

guidance::CbfParams own_params(const guidance::CbfParams& base, double d_safe_m2) {
  guidance::CbfParams p = base;
  p.d_safe_m2 = d_safe_m2;
  return p;
}

}  // namespace

std::string_view to_string(PilotKind kind) {
  return kind == PilotKind::kAgreeable ? "agreeable" : "disagreeing";
}

PilotKind parse_pilot_kind(std::string_view name) {
  if (name == "agreeable") return PilotKind::kAgreeable;
  if (name == "disagreeing") return PilotKind::kDisagreeing;
  throw std::invalid_argument("unknown pilot '" + std::string(name) +
                              "'; pilots are: agreeable, disagreeing");
}

VirtualPilot::VirtualPilot(PilotKind kind, double k_f, const guidance::CbfParams& guidance_cbf,
                           double own_d_safe_m2)
    : kind_(kind), k_f_(k_f), own_(own_params(guidance_cbf, own_d_safe_m2), 8) {}

void VirtualPilot::update(const guidance::GuidanceOutput& out, const Eigen::Vector2d& x,
                          std::span<const guidance::MovingCircle> seen_only_by_pilot, double dt_s) {
  Eigen::Vector2d push = out.raw_force_n;
  if (kind_ == PilotKind::kDisagreeing && !seen_only_by_pilot.empty()) {
    const guidance::CbfResult own = own_.filter(x, out.u_cbf_mps, seen_only_by_pilot);
    push += k_f_ * (own.u - out.u_cbf_mps);
  }
  u_ref_ += dt_s * push;
}

}  // namespace conav::sim
