#pragma once

namespace conav::planning {

/// The one list of planner parameter names: config files, JSON output, the example files, the
/// API's PlannerOverrides and the tree cache's key all go through it, so a name is written
/// once. `f(key, field)` is called with a reference to each field (double, std::size_t or
/// std::uint32_t). Units are in the key names.
template <class P, class F>
void visit_planner_params(P& p, F&& f) {
  f("k_phi", p.steering.metric.k_phi);
  f("k_delta", p.steering.metric.k_delta);
  f("speed_beta", p.steering.beta);
  f("speed_lambda", p.steering.lambda);
  f("edge_step_m", p.steering.step_m);
  f("edge_tolerance_m", p.steering.tolerance_m);
  f("edge_heading_tolerance_rad", p.steering.heading_tolerance_rad);
  f("max_turn_per_step_rad", p.steering.max_turn_per_step_rad);
  f("max_curvature_1pm", p.steering.max_curvature_1pm);
  f("max_length_factor", p.steering.max_length_factor);
  f("clearance_m", p.clearance_m);
  f("max_extend_m", p.max_extend_m);
  f("rewire_gamma", p.rewire_gamma);
  f("max_rewire_radius", p.max_rewire_radius);
  f("nearest_candidates", p.nearest_candidates);
  f("max_nodes", p.max_nodes);
  f("max_time_s", p.max_time_s);
  f("start_bias", p.start_bias);
  f("seed", p.seed);
}

}  // namespace conav::planning
