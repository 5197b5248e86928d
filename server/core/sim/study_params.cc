#include "server/core/sim/study_params.h"

#include <cmath>

#include "server/core/common/check.h"
#include "server/core/guidance/tuned_defaults.h"

namespace conav::sim {

StudyParams StudyParams::defaults() {
  StudyParams p;
  const guidance::TunedDefaults tuned = guidance::tuned_defaults();
  p.planner = tuned.planner;
  p.guidance = tuned.guidance;
  return p;
}

void validate(const StudyParams& p) {
  planning::validate(p.planner);
  guidance::validate(p.guidance);
  validate(p.robot);
  CONAV_THROW_UNLESS(
      p.robot.kind == RobotKind::kUnicycle || p.guidance.cbf_model == guidance::CbfModel::kPoint,
      "the look-ahead CBF model is for a unicycle: it needs the robot 'unicycle'");
  const ArenaParams& a = p.arena;
  geometry::validate_map(geometry::Map{a.bounds, {}});
  CONAV_THROW_UNLESS(a.static_obstacles <= 200,
                     "arena: static_obstacles must be <= 200, got " << a.static_obstacles);
  CONAV_THROW_UNLESS(std::isfinite(a.min_radius_m) && a.min_radius_m > 0.0 &&
                         std::isfinite(a.max_radius_m) && a.max_radius_m >= a.min_radius_m,
                     "arena: need 0 < min_radius_m <= max_radius_m, got "
                         << a.min_radius_m << " and " << a.max_radius_m);
  CONAV_THROW_UNLESS(std::isfinite(a.min_gap_m) && a.min_gap_m >= 0.0,
                     "arena: min_gap_m must be >= 0, got " << a.min_gap_m);
  CONAV_THROW_UNLESS(
      std::isfinite(a.side_band_m) && a.side_band_m > 0.0 &&
          2.0 * a.side_band_m < a.bounds.width_m(),
      "arena: side_band_m must be > 0 and under half the width, got " << a.side_band_m);
  const DynamicObstacleParams& d = p.dynamic;
  CONAV_THROW_UNLESS(std::isfinite(d.radius_m) && d.radius_m > 0.0,
                     "dynamic: radius_m must be > 0, got " << d.radius_m);
  CONAV_THROW_UNLESS(std::isfinite(d.speed_mps) && d.speed_mps >= 0.0,
                     "dynamic: speed_mps must be >= 0, got " << d.speed_mps);
  CONAV_THROW_UNLESS(std::isfinite(d.psi_radps) && d.psi_radps > 0.0,
                     "dynamic: psi_radps must be > 0, got " << d.psi_radps);
  CONAV_THROW_UNLESS(d.min_path_fraction >= 0.0 && d.min_path_fraction <= d.max_path_fraction &&
                         d.max_path_fraction <= 1.0,
                     "dynamic: need 0 <= min_path_fraction <= max_path_fraction <= 1");
  const SimParams& s = p.sim;
  CONAV_THROW_UNLESS(std::isfinite(s.dt_s) && s.dt_s > 0.0 && p.guidance.k_f * s.dt_s < 1.0,
                     "sim: dt_s must be > 0 with k_f dt < 1 (stable pilot), got dt "
                         << s.dt_s << " and k_f " << p.guidance.k_f);
  CONAV_THROW_UNLESS(std::isfinite(s.time_limit_s) && s.time_limit_s > 0.0,
                     "sim: time_limit_s must be > 0, got " << s.time_limit_s);
  CONAV_THROW_UNLESS(std::isfinite(s.robot_radius_m) && s.robot_radius_m >= 0.0 &&
                         s.robot_radius_m <= p.planner.clearance_m,
                     "sim: robot_radius_m must be in [0, planner clearance_m = "
                         << p.planner.clearance_m << "], got " << s.robot_radius_m);
  CONAV_THROW_UNLESS(std::isfinite(s.pilot_d_safe_m2) && s.pilot_d_safe_m2 >= 0.0,
                     "sim: pilot_d_safe_m2 must be >= 0, got " << s.pilot_d_safe_m2);
  CONAV_THROW_UNLESS(std::isfinite(s.unknown_radius_m) && s.unknown_radius_m > 0.0,
                     "sim: unknown_radius_m must be > 0, got " << s.unknown_radius_m);
}

}  // namespace conav::sim
