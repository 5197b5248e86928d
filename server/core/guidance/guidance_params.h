#pragma once

#include <cstddef>
#include <string_view>

#include "server/core/guidance/cbf_filter.h"

namespace conav::guidance {

/// Which controller the force comes from.
enum class GuidanceMode {
  kClfCbf,   ///< RRT* + CLF + CBF: F = k_f (u_cbf - u_ref), seed eq. (9). The product.
  kClfOnly,  ///< RRT* + CLF only: F = k_f (u_clf - u_ref), seed eq. (11). The seed's baseline.
  kDirect,   ///< CLF-CBF toward x_f with no tree: the seed's Fig. 2 foil (local minima).
};

/// "clf-cbf", "clf", "direct".
std::string_view to_string(GuidanceMode mode);
/// @throws std::invalid_argument for any other name, listing the known ones.
GuidanceMode parse_guidance_mode(std::string_view name);

/// What the CBF keeps safe (README, "A CBF for the unicycle").
enum class CbfModel {
  kPoint,      ///< The seed's: the robot's centre, x' = u (exact for a point robot).
  kLookahead,  ///< A unicycle's look-ahead point p = x + l e(theta), fully actuated.
};

/// "point", "lookahead".
std::string_view to_string(CbfModel model);
/// @throws std::invalid_argument for any other name, listing the known ones.
CbfModel parse_cbf_model(std::string_view name);

/// Constants of Algorithm 1 and eq. (5)-(11). Units in the names; ranges in validate().
struct GuidanceParams {
  GuidanceMode mode = GuidanceMode::kClfCbf;
  /// Chosen per run or session, like mode (not a key of the parameter lists).
  CbfModel cbf_model = CbfModel::kPoint;
  /// Force gain k_f of eq. (9) (N per m/s). > 0.
  double k_f = 10.0;
  /// CLF decay rate p of eq. (2)/(6) (1/s). > 0.
  double p = 1.6;
  /// CBF-QP of eq. (8), including U (the speed limit shared with the CLF).
  CbfParams cbf;
  /// Algorithm 2's lookahead c, in path points (the path's spacing is the planner's step).
  std::size_t lookahead_points = 20;
  /// Algorithm 2's d_max: farther than this from P and the pilot has rejected it (m). > 0.
  double d_max_m = 0.6;
  /// Algorithm 1's epsilon: at the goal when |x - x_f| < this (m). > 0.
  double goal_tolerance_m = 0.15;
  /// Algorithm 1, line 8: a command no faster than this is "u_ref = 0" (m/s). >= 0.
  double zero_command_mps = 1e-6;
  /// Haptic split gains k_v (N/N) and k_omega (N/rad) of seed §IV-B. > 0.
  double k_v = 1.0;
  double k_omega = 1.0;
  /// Where F_omega comes from. false: the seed's §IV-B, k_omega atan(lateral / longitudinal)
  /// of F (for a force behind the robot it cues the turn of a vehicle backing up). true:
  /// k_omega atan2 of u_cbf in the robot's frame, i.e. turn toward the safe velocity and not
  /// at all once heading along it; for stations that only drive forward, where the seed's cue
  /// turns a robot away from a goal behind its shoulder.
  bool turn_toward_safe_velocity = false;
  /// The most force a reply may carry to a haptic device (N); the server bounds each reply's
  /// F, raw force and F_v/F_omega to it after the step. The step itself never applies it (the
  /// study's virtual pilots follow the unbounded force). Above k_f * 2 * max speed by default,
  /// so it bounds only what is wrong. > 0.
  double max_force_n = 25.0;
  /// The safety shield, off by default (the seed's pilot has full authority): the pilot's
  /// command is filtered by the same CBF at the robot's latest pose before it drives the
  /// robot (Shield). The force is the same either way.
  bool shield = false;
  /// The look-ahead shield's braking margin: its own a, more cautious than the guidance's
  /// (the last line of defence assumes the robot brakes slowly), and it always counts the
  /// obstacles' velocities, whatever use_obstacle_velocity says (README, "The safety
  /// shield"). 0: no margin.
  double shield_braking_decel_mps2 = 0.15;
  /// The base's accelerations as the look-ahead shield's way-out check assumes them (a
  /// LIMO's, as the study's robot: ours, the data sheet has none). > 0.
  double shield_accel_mps2 = 1.0;
  double shield_yaw_accel_radps2 = 4.0;
  /// On a grid map, the CBF (and the shield) sees the blocking cells within this distance of
  /// the robot (m), the nearest in each of grid_max_constraints equal sectors around it, each
  /// as a circle covering its cell (docs/maps.md). (0, 10].
  double grid_range_m = 2.0;
  /// [1, 64].
  std::size_t grid_max_constraints = 16;
};

/// @throws std::invalid_argument naming the first parameter outside its range.
void validate(const GuidanceParams& params);

}  // namespace conav::guidance
