#pragma once

#include <cstddef>
#include <cstdint>

#include "server/core/guidance/guidance_fields.h"
#include "server/core/planning/planner_fields.h"
#include "server/core/planning/planner_params.h"
#include "server/core/sim/study_params.h"

namespace conav::config {

/// The one list of parameter names: config files, JSON output and the example files all go
/// through these visitors, so a name is written once. `f(key, field)` is called with a
/// reference to each field (double, std::size_t, std::uint32_t, int or bool). Units are in
/// the key names.

using guidance::visit_guidance_params;
using planning::visit_planner_params;

template <class P, class F>
void visit_arena_params(P& p, F&& f) {
  f("x_min_m", p.bounds.x_min);
  f("y_min_m", p.bounds.y_min);
  f("x_max_m", p.bounds.x_max);
  f("y_max_m", p.bounds.y_max);
  f("static_obstacles", p.static_obstacles);
  f("min_radius_m", p.min_radius_m);
  f("max_radius_m", p.max_radius_m);
  f("min_gap_m", p.min_gap_m);
  f("side_band_m", p.side_band_m);
}

template <class P, class F>
void visit_dynamic_params(P& p, F&& f) {
  f("enabled", p.enabled);
  f("radius_m", p.radius_m);
  f("speed_mps", p.speed_mps);
  f("psi_radps", p.psi_radps);
  f("min_path_fraction", p.min_path_fraction);
  f("max_path_fraction", p.max_path_fraction);
}

template <class P, class F>
void visit_sim_params(P& p, F&& f) {
  f("dt_s", p.dt_s);
  f("time_limit_s", p.time_limit_s);
  f("robot_radius_m", p.robot_radius_m);
  f("pilot_d_safe_m2", p.pilot_d_safe_m2);
  f("unknown_radius_m", p.unknown_radius_m);
}

template <class P, class F>
void visit_robot_params(P& p, F&& f) {
  f("max_speed_mps", p.max_speed_mps);
  f("max_yaw_rate_radps", p.max_yaw_rate_radps);
  f("max_accel_mps2", p.max_accel_mps2);
  f("max_yaw_accel_radps2", p.max_yaw_accel_radps2);
}

/// `g(section, visit)` for each section of a study file, where visit(f) runs the section's
/// visitor with `f`.
template <class P, class G>
void visit_study_sections(P& p, G&& g) {
  g("arena", [&](auto&& f) { visit_arena_params(p.arena, f); });
  g("dynamic_obstacle", [&](auto&& f) { visit_dynamic_params(p.dynamic, f); });
  g("sim", [&](auto&& f) { visit_sim_params(p.sim, f); });
  g("planner", [&](auto&& f) { visit_planner_params(p.planner, f); });
  g("guidance", [&](auto&& f) { visit_guidance_params(p.guidance, f); });
  g("robot", [&](auto&& f) { visit_robot_params(p.robot, f); });
}

}  // namespace conav::config
