#include "server/core/planning/planner_params.h"

#include <cmath>

#include "server/core/common/check.h"

namespace conav::planning {

void validate(const PlannerParams& p) {
  validate(p.steering);
  CONAV_THROW_UNLESS(std::isfinite(p.clearance_m) && p.clearance_m >= 0.0,
                     "planner: clearance_m must be >= 0, got " << p.clearance_m);
  CONAV_THROW_UNLESS(std::isfinite(p.max_extend_m) && p.max_extend_m > 0.0,
                     "planner: max_extend_m must be > 0, got " << p.max_extend_m);
  CONAV_THROW_UNLESS(std::isfinite(p.rewire_gamma) && p.rewire_gamma > 0.0,
                     "planner: rewire_gamma must be > 0, got " << p.rewire_gamma);
  CONAV_THROW_UNLESS(std::isfinite(p.max_rewire_radius) && p.max_rewire_radius > 0.0,
                     "planner: max_rewire_radius must be > 0, got " << p.max_rewire_radius);
  CONAV_THROW_UNLESS(p.nearest_candidates >= 1,
                     "planner: nearest_candidates must be >= 1, got " << p.nearest_candidates);
  CONAV_THROW_UNLESS(p.max_nodes >= 2 && p.max_nodes <= 10'000'000,
                     "planner: max_nodes must be in [2, 10000000], got " << p.max_nodes);
  CONAV_THROW_UNLESS(std::isfinite(p.max_time_s) && p.max_time_s > 0.0,
                     "planner: max_time_s must be > 0, got " << p.max_time_s);
  CONAV_THROW_UNLESS(std::isfinite(p.start_bias) && p.start_bias >= 0.0 && p.start_bias < 1.0,
                     "planner: start_bias must be in [0, 1), got " << p.start_bias);
}

}  // namespace conav::planning
