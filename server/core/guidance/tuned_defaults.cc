#include "server/core/guidance/tuned_defaults.h"

namespace conav::guidance {

TunedDefaults tuned_defaults() {
  TunedDefaults d;
  d.planner.max_nodes = 2000;
  // The CBF's ring around an obstacle of radius r lies sqrt(r^2 + d_safe) - r beyond it: 0.41 m
  // for the smallest (0.4 m). A path closer than that is one the CBF will not let the pilot
  // follow, so the planner keeps at least that much.
  d.planner.clearance_m = 0.45;
  d.guidance.k_f = 10.0;
  d.guidance.p = 1.6;
  d.guidance.cbf.q = 4.0;
  // h >= 0 keeps the robot's centre sqrt(r^2 + 0.5) from an obstacle's: 0.07 m clear of the
  // robot's 0.2 m radius for the largest obstacle (0.8 m), more for smaller ones.
  d.guidance.cbf.d_safe_m2 = 0.5;
  d.guidance.cbf.max_speed_mps = 1.0;
  d.guidance.lookahead_points = 20;
  d.guidance.d_max_m = 0.6;
  d.guidance.goal_tolerance_m = 0.15;
  return d;
}

}  // namespace conav::guidance
