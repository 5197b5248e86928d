#pragma once

namespace conav::guidance {

/// The one list of guidance parameter names: config files, JSON output, the example files and
/// the API's GuidanceOverrides all go through it. `f(key, field)` is called with a reference
/// to each field (double, std::size_t, int or bool). Units are in the key names.
/// The guidance constants; `mode` and `cbf_model` are not among them (chosen per run).
template <class P, class F>
void visit_guidance_params(P& p, F&& f) {
  f("k_f", p.k_f);
  f("p", p.p);
  f("q", p.cbf.q);
  f("d_safe_m2", p.cbf.d_safe_m2);
  f("robot_radius_m", p.cbf.robot_radius_m);
  f("max_speed_mps", p.cbf.max_speed_mps);
  f("speed_polygon_sides", p.cbf.speed_polygon_sides);
  f("use_obstacle_velocity", p.cbf.use_obstacle_velocity);
  f("lookahead_points", p.lookahead_points);
  f("d_max_m", p.d_max_m);
  f("goal_tolerance_m", p.goal_tolerance_m);
  f("zero_command_mps", p.zero_command_mps);
  f("k_v", p.k_v);
  f("k_omega", p.k_omega);
  f("turn_toward_safe_velocity", p.turn_toward_safe_velocity);
  f("max_force_n", p.max_force_n);
  f("cbf_lookahead_m", p.cbf.lookahead_m);
  f("max_yaw_rate_radps", p.cbf.max_yaw_rate_radps);
  f("braking_decel_mps2", p.cbf.braking_decel_mps2);
  f("shield", p.shield);
  f("shield_braking_decel_mps2", p.shield_braking_decel_mps2);
  f("shield_accel_mps2", p.shield_accel_mps2);
  f("shield_yaw_accel_radps2", p.shield_yaw_accel_radps2);
  f("grid_range_m", p.grid_range_m);
  f("grid_max_constraints", p.grid_max_constraints);
}

}  // namespace conav::guidance
