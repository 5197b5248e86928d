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
  /// The input set U: |u| <= max_speed, as the regular polygon of `speed_polygon_sides`
  /// sides inscribed in that disk (so the QP stays linear; 16 sides reach 98 % of the disk).
  double max_speed_mps = 1.0;
  int speed_polygon_sides = 16;
  /// Include the obstacles' velocities: 2(x - o)^T (u - v_o) + q h >= 0 holds h >= 0 for
  /// moving obstacles too. Off is the seed's form (v_o taken as 0).
  bool use_obstacle_velocity = false;
};

/// @throws std::invalid_argument when a value is outside its documented range.
void validate(const CbfParams& params);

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

 private:
  CbfParams params_;
  std::vector<HalfPlane> constraints_;    ///< Obstacles first, then U's sides.
  std::vector<Eigen::Vector2d> polygon_;  ///< Outward normals of U's sides.
  double polygon_offset_ = 0.0;           ///< U: normal . u <= offset.
};

}  // namespace conav::guidance
