#pragma once

#include "conav/v1/conav.pb.h"
#include "server/core/guidance/guidance.h"
#include "server/core/guidance/setpoint_force.h"

namespace conav::convert {

/// The guidance reply as both sides read it: the set-point the server writes and a station
/// renders from, and the guidance output for clients that act on it as the core would.

/// The set-point's fields of a reply (heading, k_f, k_v, k_omega, turn cue, line 8's
/// threshold, max_force_n, no_force, the CBF model).
void fill(const guidance::ForceSetpoint& setpoint, v1::GuidanceReply* out);
/// The set-point a reply carries, for stations that render the force themselves
/// (guidance::force_at); no_force for any reply whose force is zero whatever the command, for
/// one with a non-finite value, and for one without a positive max_force_n.
guidance::ForceSetpoint setpoint(const v1::GuidanceReply& reply);
/// The guidance output a reply carries, for clients that act on it as the core would (the
/// virtual pilots of conav-mock). Fields the wire does not carry stay at their defaults.
guidance::GuidanceOutput guidance_output(const v1::GuidanceReply& reply);

}  // namespace conav::convert
