#include "server/core/sim/virtual_pilot.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace conav::sim {
std::string_view to_string(PilotKind kind) {
  switch (kind) {
    case PilotKind::kAgreeable:
      return "agreeable";
    case PilotKind::kDisagreeing:
      return "disagreeing";
    case PilotKind::kAdversarial:
      return "adversarial";
  }
  return "?";
}

PilotKind parse_pilot_kind(std::string_view name) {
  for (PilotKind k : {PilotKind::kAgreeable, PilotKind::kDisagreeing, PilotKind::kAdversarial}) {
    if (name == to_string(k)) return k;
  }
  throw std::invalid_argument("unknown pilot '" + std::string(name) +
                              "'; pilots are: agreeable, disagreeing, adversarial");
}

namespace {

/// +1 to pass `o` counter-clockwise (on the robot's left when facing it), -1 clockwise: the
/// side whose passing point, just outside `o`, is farther from every other obstacle.
double roomier_side(const Eigen::Vector2d& x, const guidance::MovingCircle& o,
                    std::span<const guidance::MovingCircle> others) {
  const Eigen::Vector2d to_o = (o.center - x).normalized();
  const Eigen::Vector2d left(-to_o.y(), to_o.x());
  const auto room = [&](const Eigen::Vector2d& p) {
    double r = std::numeric_limits<double>::infinity();
    for (const guidance::MovingCircle& c : others)
      r = std::min(r, (p - c.center).norm() - c.radius_m);
    return r;
  };
  const double reach = o.radius_m + 0.5;
  // Counter-clockwise round o, as seen from x, passes on x's right: o's centre minus `left`.
  return room(o.center - reach * left) >= room(o.center + reach * left) ? 1.0 : -1.0;
}

}  // namespace

VirtualPilot::VirtualPilot(PilotKind kind, double k_f, const guidance::CbfParams& guidance_cbf,
                           double own_d_safe_m2)
    : kind_(kind),
      k_f_(k_f),
      max_speed_mps_(guidance_cbf.max_speed_mps),
      own_(guidance_cbf, 64),
      extra_radius_sq_m2_(std::max(0.0, own_d_safe_m2 - guidance_cbf.d_safe_m2)) {}

Eigen::Vector2d VirtualPilot::toward_nearest(const Eigen::Vector2d& x,
                                             std::span<const guidance::MovingCircle> known,
                                             std::span<const guidance::MovingCircle> others) {
  Eigen::Vector2d best = Eigen::Vector2d::Zero();
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto list : {known, others}) {
    for (const guidance::MovingCircle& o : list) {
      const double d = (o.center - x).norm() - o.radius_m;
      if (d < nearest && (o.center - x).norm() > 1e-9) {
        nearest = d;
        best = (o.center - x).normalized();
      }
    }
  }
  return best;
}

void VirtualPilot::update(const guidance::GuidanceOutput& out, const Eigen::Vector2d& x,
                          std::span<const guidance::MovingCircle> known,
                          std::span<const guidance::MovingCircle> seen_only_by_pilot, double dt_s) {
  if (kind_ == PilotKind::kAdversarial) {
    const Eigen::Vector2d target = max_speed_mps_ * toward_nearest(x, known, seen_only_by_pilot);
    u_ref_ += dt_s * k_f_ * (target - u_ref_);
    return;
  }
  Eigen::Vector2d push = out.raw_force_n;
  if (kind_ == PilotKind::kDisagreeing && !seen_only_by_pilot.empty()) {
    push += detour_push(out, x, known, seen_only_by_pilot, u_ref_.norm(), dt_s);
  }
  u_ref_ += dt_s * push;
}

Eigen::Vector2d VirtualPilot::detour_push(
    const guidance::GuidanceOutput& out, const Eigen::Vector2d& x,
    std::span<const guidance::MovingCircle> known,
    std::span<const guidance::MovingCircle> seen_only_by_pilot, double speed_mps, double dt_s) {
  if (kind_ != PilotKind::kDisagreeing || seen_only_by_pilot.empty()) {
    return Eigen::Vector2d::Zero();
  }
  seen_.assign(known.begin(), known.end());
  // The nearest obstacle only the pilot sees, by the pilot's own barrier.
  std::size_t near = 0;
  double h = std::numeric_limits<double>::infinity();
  for (const guidance::MovingCircle& o : seen_only_by_pilot) {
    guidance::MovingCircle grown = o;
    grown.radius_m = std::sqrt(o.radius_m * o.radius_m + extra_radius_sq_m2_);
    const double ho = own_.barrier(x, grown);
    if (ho < h) {
      h = ho;
      near = seen_.size();
    }
    seen_.push_back(grown);
  }
  // Noticed within 2 m^2 of the buffer's edge; the push grows to full speed at the edge.
  constexpr double kNotice_m2 = 2.0;
  Eigen::Vector2d nominal = out.u_cbf_mps;
  if (h < kNotice_m2) {
    const Eigen::Vector2d away = (x - seen_[near].center).normalized();
    const Eigen::Vector2d tangent(-away.y(), away.x());
    if (detour_sign_ == 0.0) detour_sign_ = roomier_side(x, seen_[near], known);
    stuck_s_ = speed_mps < 0.15 ? stuck_s_ + dt_s : 0.0;
    if (stuck_s_ > 3.0) {
      detour_sign_ = -detour_sign_;
      stuck_s_ = 0.0;
    }
    const double weight = std::clamp(1.0 - h / kNotice_m2, 0.0, 1.0);
    nominal += weight * max_speed_mps_ * detour_sign_ * tangent;
  } else {
    detour_sign_ = 0.0;
    stuck_s_ = 0.0;
  }
  const guidance::CbfResult own = own_.filter(x, nominal, seen_);
  return k_f_ * (own.u - out.u_cbf_mps);
}

}  // namespace conav::sim
