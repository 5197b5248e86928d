#include "server/core/guidance/guidance_params.h"

#include <cmath>
#include <string>

#include "server/core/common/check.h"

namespace conav::guidance {

std::string_view to_string(GuidanceMode mode) {
  switch (mode) {
    case GuidanceMode::kClfCbf:
      return "clf-cbf";
    case GuidanceMode::kClfOnly:
      return "clf";
    case GuidanceMode::kDirect:
      return "direct";
  }
  return "?";
}

GuidanceMode parse_guidance_mode(std::string_view name) {
  for (GuidanceMode m : {GuidanceMode::kClfCbf, GuidanceMode::kClfOnly, GuidanceMode::kDirect}) {
    if (name == to_string(m)) return m;
  }
  throw std::invalid_argument("unknown guidance mode '" + std::string(name) +
                              "'; modes are: direct, clf, clf-cbf");
}

std::string_view to_string(CbfModel model) {
  return model == CbfModel::kLookahead ? "lookahead" : "point";
}

CbfModel parse_cbf_model(std::string_view name) {
  for (CbfModel m : {CbfModel::kPoint, CbfModel::kLookahead}) {
    if (name == to_string(m)) return m;
  }
  throw std::invalid_argument("unknown CBF model '" + std::string(name) +
                              "'; models are: point, lookahead");
}

void validate(const GuidanceParams& p) {
  validate(p.cbf);
  CONAV_THROW_UNLESS(
      std::isfinite(p.shield_braking_decel_mps2) && p.shield_braking_decel_mps2 >= 0.0,
      "guidance: shield_braking_decel_mps2 must be >= 0, got " << p.shield_braking_decel_mps2);
  CONAV_THROW_UNLESS(
      std::isfinite(p.grid_range_m) && p.grid_range_m > 0.0 && p.grid_range_m <= 10.0,
      "guidance: grid_range_m must be in (0, 10] m, got " << p.grid_range_m);
  CONAV_THROW_UNLESS(
      p.grid_max_constraints >= 1 && p.grid_max_constraints <= 64,
      "guidance: grid_max_constraints must be in [1, 64], got " << p.grid_max_constraints);
  CONAV_THROW_UNLESS(std::isfinite(p.k_f) && p.k_f > 0.0,
                     "guidance: k_f must be > 0, got " << p.k_f);
  CONAV_THROW_UNLESS(std::isfinite(p.p) && p.p > 0.0, "guidance: p must be > 0, got " << p.p);
  CONAV_THROW_UNLESS(p.lookahead_points <= 100'000,
                     "guidance: lookahead_points must be <= 100000, got " << p.lookahead_points);
  CONAV_THROW_UNLESS(std::isfinite(p.d_max_m) && p.d_max_m > 0.0,
                     "guidance: d_max_m must be > 0, got " << p.d_max_m);
  CONAV_THROW_UNLESS(std::isfinite(p.goal_tolerance_m) && p.goal_tolerance_m > 0.0,
                     "guidance: goal_tolerance_m must be > 0, got " << p.goal_tolerance_m);
  CONAV_THROW_UNLESS(std::isfinite(p.zero_command_mps) && p.zero_command_mps >= 0.0,
                     "guidance: zero_command_mps must be >= 0, got " << p.zero_command_mps);
  CONAV_THROW_UNLESS(std::isfinite(p.k_v) && p.k_v > 0.0,
                     "guidance: k_v must be > 0, got " << p.k_v);
  CONAV_THROW_UNLESS(std::isfinite(p.k_omega) && p.k_omega > 0.0,
                     "guidance: k_omega must be > 0, got " << p.k_omega);
  CONAV_THROW_UNLESS(std::isfinite(p.max_force_n) && p.max_force_n > 0.0,
                     "guidance: max_force_n must be > 0, got " << p.max_force_n);
}

}  // namespace conav::guidance
