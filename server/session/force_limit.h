#pragma once

#include "server/core/guidance/guidance.h"

namespace conav::session {

/// What bounding a guidance output did.
struct ForceBound {
  bool limited = false;  ///< A force was over the limit and was scaled down to it.
  bool invalid = false;  ///< Something was not finite: every force and velocity zeroed.
};

/// The last word on what a guidance reply may carry to a haptic device: any non-finite value
/// zeroes every force and velocity (and says so); F, the raw force and the haptic split are
/// each scaled to at most `max_force_n` (N). Applied to the copy that goes out, after the
/// guidance step; the core's own outputs, which the study and its virtual pilots follow, are
/// never bounded, so no reproduction result depends on it.
ForceBound bound_force(guidance::GuidanceOutput& out, double max_force_n);

}  // namespace conav::session
