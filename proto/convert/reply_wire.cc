#include "proto/convert/reply_wire.h"

#include <cmath>

#include "proto/convert/geometry_wire.h"

namespace conav::convert {

void fill(const guidance::ForceSetpoint& sp, v1::GuidanceReply* out) {
  out->set_heading_rad(sp.heading_rad);
  out->set_k_f(sp.k_f);
  out->set_k_v(sp.k_v);
  out->set_k_omega(sp.k_omega);
  out->set_turn_cue(sp.turn_toward_safe_velocity ? v1::TURN_CUE_TOWARD_SAFE_VELOCITY
                                                 : v1::TURN_CUE_SEED);
  out->set_zero_command_mps(sp.zero_command_mps);
  out->set_max_force_n(sp.max_force_n);
  out->set_no_force(sp.no_force);
  out->set_cbf_model(sp.lookahead_m > 0.0 ? v1::CBF_MODEL_LOOKAHEAD : v1::CBF_MODEL_POINT);
  out->set_cbf_lookahead_m(sp.lookahead_m);
}

guidance::GuidanceOutput guidance_output(const v1::GuidanceReply& r) {
  guidance::GuidanceOutput o;
  o.force_n = from_proto(r.force_n());
  o.raw_force_n = from_proto(r.raw_force_n());
  o.haptic = {r.force_linear_n(), r.force_angular_n()};
  o.u_clf_mps = from_proto(r.u_clf_mps());
  o.u_cbf_mps = from_proto(r.u_cbf_mps());
  o.temp_goal_m = from_proto(r.temp_goal_m());
  o.path_id = r.has_path_id() ? r.path_id() : planning::kNoNode;
  o.new_path = r.new_path();
  o.at_goal = r.at_goal();
  o.qp_infeasible = r.qp_infeasible();
  o.zero_command = r.zero_command();
  o.invalid_input = r.rejected();
  return o;
}

guidance::ForceSetpoint setpoint(const v1::GuidanceReply& r) {
  guidance::ForceSetpoint sp;
  sp.u_target_mps = from_proto(r.u_cbf_mps());
  sp.heading_rad = r.heading_rad();
  sp.k_f = r.k_f();
  sp.k_v = r.k_v();
  sp.k_omega = r.k_omega();
  sp.zero_command_mps = r.zero_command_mps();
  sp.max_force_n = r.max_force_n();
  sp.turn_toward_safe_velocity = r.turn_cue() == v1::TURN_CUE_TOWARD_SAFE_VELOCITY;
  sp.lookahead_m = r.cbf_model() == v1::CBF_MODEL_LOOKAHEAD ? r.cbf_lookahead_m() : 0.0;
  // Anything not finite renders nothing rather than a wrong force (nor a look-ahead model
  // without a positive l).
  const bool lookahead_ok = r.cbf_model() != v1::CBF_MODEL_LOOKAHEAD ||
                            (std::isfinite(sp.lookahead_m) && sp.lookahead_m > 0.0);
  const bool finite =
      lookahead_ok && sp.u_target_mps.allFinite() && std::isfinite(sp.heading_rad) &&
      std::isfinite(sp.k_f) && std::isfinite(sp.k_v) && std::isfinite(sp.k_omega) &&
      std::isfinite(sp.zero_command_mps) && std::isfinite(sp.max_force_n) && sp.max_force_n > 0.0;
  sp.no_force = r.no_force() || r.planning() || r.rejected() || r.at_goal() || r.output_invalid() ||
                r.robot_lost() || !finite;
  return sp;
}

}  // namespace conav::convert
