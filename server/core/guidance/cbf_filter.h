#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "server/core/guidance/obstacle.h"
#include "server/core/guidance/qp2d.h"

namespace conav::guidance {

/// Parameters of the CBF safety filter (seed eq. (7)-(8)).
struct CbfParams {
  /// Gain of the linear class-K function alpha(h) = q h (1/s). > 0.
  double q = 1.0;
  /// The buffer of eq. (7), h = |x - o|^2 - r^2 - d_safe: m^2, as in the seed. The barrier's
  /// zero level is at distance sqrt(r^2 + d_safe) from the centre. >= 0.
  double d_safe_m2 = 0.5;
  /// The robot's footprint radius R (m): every obstacle's barrier counts its radius plus R,
  /// h = |x - o|^2 - (r + R)^2 - d_safe, so the margin beyond contact is the same for a wall's
  /// cells and for a person (README, "Safety on grids"). 0, the seed's: a point robot, whose
  /// d_safe alone keeps it off the obstacles. [0, 2].
  double robot_radius_m = 0.0;
  /// The input set U: |u| <= max_speed, as the regular polygon of `speed_polygon_sides`
  /// sides inscribed in that disk (so the QP stays linear; 16 sides reach 98 % of the disk).
  double max_speed_mps = 1.0;
  int speed_polygon_sides = 16;
  /// Include the obstacles' velocities: 2(x - o)^T (u - v_o) + q h >= 0 holds h >= 0 for
  /// moving obstacles too. Off is the seed's form (v_o taken as 0).
  bool use_obstacle_velocity = false;
  /// The look-ahead model only (CbfModel::kLookahead): the distance l of the controlled point
  /// p = x + l [cos theta, sin theta] ahead of the axle (m), and the unicycle's turn-rate
  /// limit, which with max_speed_mps makes its input set: |v| <= max_speed, |omega| <= this.
  double lookahead_m = 0.1;
  double max_yaw_rate_radps = 2.0;
  /// The look-ahead model only: the deceleration (m/s^2) the loop can count on when it must
  /// stop (the robot's, and the pilot's hand answering the force); each obstacle's zero level
  /// grows by the braking distance s^2 / (2 a) of the speed s at which p and the obstacle are
  /// closing now (README, "Braking margin"). 0: none, a velocity-level barrier only.
  double braking_decel_mps2 = 0.5;
};

/// @throws std::invalid_argument when a value is outside its documented range.
void validate(const CbfParams& params);

/// The radius obstacle `radius_m` counts in every barrier: its own and the robot's.
inline double barrier_radius_m(double radius_m, const CbfParams& p) {
  return radius_m + p.robot_radius_m;
}

/// What the filter did.
enum class CbfOutcome : std::uint8_t {
  kSolved,             ///< The QP with every obstacle and U was solved exactly.
  kSpeedLimitDropped,  ///< Infeasible with U: solved without it (safety before speed).
  kStopped,            ///< Infeasible even without U: u = 0 (fail safe for static obstacles).
};

/// Marks a constraint of U in CbfResult::active.
inline constexpr std::uint32_t kSpeedLimitConstraint = 0xFFFFFFFFu;

struct CbfResult {
  Eigen::Vector2d u = Eigen::Vector2d::Zero();
  CbfOutcome outcome = CbfOutcome::kSolved;
  std::uint8_t num_active = 0;
  /// Obstacle indices of the active constraints, or kSpeedLimitConstraint.
  std::array<std::uint32_t, 2> active{};
  /// min_i h_i(x) (m^2); +infinity without obstacles.
  double min_barrier = 0.0;
};

/// The CBF-QP of seed eq. (8) over all obstacles at once, for the point robot x' = u:
///   min 1/2 |u - u_nom|^2  s.t.  2 (x - o_i)^T (u - v_i) + q h_i(x) >= 0  for every i,  u in U,
/// with h_i = |x - o_i|^2 - r_i^2 - d_safe (eq. (7)). Contract (Ames et al. 2019): while the
/// robot follows u and the QP is solved, h_i(x) >= 0 stays true, i.e. no obstacle comes
/// nearer than sqrt(r_i^2 + d_safe) to the robot's centre.
/// Solved exactly by solve_qp2d; when it is infeasible the fallbacks of CbfOutcome apply, in
/// that order. Never returns NaN for finite input. Allocates only when an obstacle list is
/// longer than its buffers were sized for (the constructor's count, or reserve()).
class CbfFilter {
 public:
  /// @throws std::invalid_argument when `params` fails validate().
  explicit CbfFilter(const CbfParams& params, std::size_t expected_obstacles = 64);

  const CbfParams& params() const { return params_; }

  /// Sizes the buffers so that filter() allocates nothing for up to `obstacles` obstacles.
  void reserve(std::size_t obstacles);

  /// h_i of eq. (7) for one obstacle.
  double barrier(const Eigen::Vector2d& x, const MovingCircle& o) const;

  CbfResult filter(const Eigen::Vector2d& x, const Eigen::Vector2d& u_nominal,
                   std::span<const MovingCircle> obstacles);

  /// The look-ahead barrier of obstacle `o` at the look-ahead point p (README, "A CBF for the
  /// unicycle"): h_p = |p - o|^2 - (rho + l)^2 with rho = sqrt(r^2 + d_safe), eq. (7)'s zero
  /// level. h_p >= 0 keeps the robot's centre x = p - l e(theta) at least rho from o, the point
  /// model's guarantee; with l = 0 it is eq. (7) itself.
  double lookahead_barrier(const Eigen::Vector2d& p, const MovingCircle& o,
                           const Eigen::Vector2d& p_velocity = Eigen::Vector2d::Zero()) const;

  /// The CBF-QP for a unicycle at `pose` through its look-ahead point p, which is fully
  /// actuated: p' = R(theta) [v, l omega]. Solves
  ///   min 1/2 |u - u_nominal|^2  s.t.  2 (p - o_i)^T (u - v_i) + q h_p,i >= 0,  u in U_p,
  /// where U_p is the unicycle's box |v| <= max_speed, |omega| <= max_yaw_rate seen at p (four
  /// half-planes along and across the heading). u is p's velocity; lookahead_twist() maps it
  /// to (v, omega) exactly. Same fallbacks and contract as filter(), for h_p.
  /// `p_velocity` is p's velocity now (the robot's measured twist through lookahead_velocity),
  /// for the braking margin.
  CbfResult filter_lookahead(const Eigen::Vector2d& position_m, double heading_rad,
                             const Eigen::Vector2d& u_nominal,
                             std::span<const MovingCircle> obstacles,
                             const Eigen::Vector2d& p_velocity = Eigen::Vector2d::Zero());

  /// After filter_lookahead() found no safe velocity within the unicycle's limits: the
  /// velocity of p within them that violates the worst of its obstacle constraints least
  /// (the largest smallest normalised slack (a_i . u - b_i) / |a_i| over a 21 x 21 grid of
  /// U, the nearest to `u_nominal` among equals). Every constraint counts, so escaping one
  /// obstacle never drives into another (the limits cut the unbounded escape of
  /// kSpeedLimitDropped to a direction that could). The shield's answer when nothing is safe,
  /// and the look-ahead guidance's (Guidance::step): the force then asks for it.
  Eigen::Vector2d least_violating_lookahead(const Eigen::Vector2d& u_nominal,
                                            double heading_rad) const;

 private:
  /// Solves over constraints_ (the first `num_obstacles` are obstacles) with the fallbacks.
  void solve(const Eigen::Vector2d& u_nominal, std::size_t num_obstacles, CbfResult& result) const;

  CbfParams params_;
  std::vector<HalfPlane> constraints_;    ///< Obstacles first, then U's sides.
  std::size_t num_obstacles_ = 0;         ///< Of the last filter.
  std::vector<Eigen::Vector2d> polygon_;  ///< Outward normals of U's sides.
  double polygon_offset_ = 0.0;           ///< U: normal . u <= offset.
};

}  // namespace conav::guidance
