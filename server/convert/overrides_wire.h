#pragma once

#include "conav/v1/conav.pb.h"
#include "server/core/guidance/guidance_params.h"
#include "server/core/planning/planner_params.h"

namespace conav::convert {

/// A session's parameter overrides, mapped by name: every field of PlannerOverrides (and of
/// GuidanceOverrides but `mode`) is named as a parameter in the core's field list
/// (planning::visit_planner_params, guidance::visit_guidance_params) and sets that parameter
/// when present. So a new knob is a field in its params struct, its line in the field list,
/// and a field of the same name in the proto (with its range in wire_limits.h); nothing here
/// changes. Each numeric value is checked against its physical range (kOverrideRanges).

/// @throws WireError for a value outside its range;
///   std::logic_error when a proto field's type cannot hold its parameter's, or a numeric one
///   has no range (programming errors, caught by the tests).
void apply_overrides(const v1::PlannerOverrides& overrides, planning::PlannerParams& params);
void apply_overrides(const v1::GuidanceOverrides& overrides, guidance::GuidanceParams& params);

}  // namespace conav::convert
