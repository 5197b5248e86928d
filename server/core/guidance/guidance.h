#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "server/core/geometry/pose2.h"
#include "server/core/guidance/cbf_filter.h"
#include "server/core/guidance/guidance_params.h"
#include "server/core/guidance/haptic_split.h"
#include "server/core/guidance/obstacle.h"
#include "server/core/guidance/path_tracker.h"
#include "server/core/guidance/setpoint_force.h"

namespace conav::guidance {

/// One guidance step's input: the robot's state and the pilot's command, map frame.
struct GuidanceInput {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  double heading_rad = 0.0;
  /// The pilot's command u_ref as a planar velocity of the point the CBF model keeps safe: a
  /// unicycle's (v, omega) enters through command_velocity() (v e(theta) for the point model,
  /// R(theta) [v, l omega] for the look-ahead point).
  Eigen::Vector2d u_ref_mps = Eigen::Vector2d::Zero();
  /// The robot's measured twist, for the look-ahead model's braking margin (0: at rest).
  double speed_mps = 0.0;
  double yaw_rate_radps = 0.0;
};

/// Everything one step of Algorithm 1 found.
struct GuidanceOutput {
  /// F of eq. (9) (or (11) in kClfOnly), N; 0 when u_ref = 0 (line 8), at the goal, or on
  /// rejected input.
  Eigen::Vector2d force_n = Eigen::Vector2d::Zero();
  /// The same disagreement without line 8: k_f (u_target - u_ref). What a pilot who is not
  /// braking feels; equal to force_n whenever u_ref != 0.
  Eigen::Vector2d raw_force_n = Eigen::Vector2d::Zero();
  HapticForce haptic;  ///< force_n split onto the stylus axes.
  Eigen::Vector2d u_clf_mps = Eigen::Vector2d::Zero();
  /// u_cbf of eq. (8); equals u_clf in kClfOnly (no QP is solved there).
  Eigen::Vector2d u_cbf_mps = Eigen::Vector2d::Zero();
  Eigen::Vector2d temp_goal_m = Eigen::Vector2d::Zero();  ///< x_tg (x_f in kDirect).
  /// The point guided and kept safe: the robot's centre, or its look-ahead point.
  Eigen::Vector2d control_point_m = Eigen::Vector2d::Zero();
  ForceSetpoint setpoint;  ///< What the force was computed from (for stations and pilots).
  planning::NodeId path_id = planning::kNoNode;  ///< First node of P; kNoNode in kDirect.
  double distance_to_path_m = 0.0;
  double min_barrier_m2 = 0.0;  ///< min_i h_i(x); +infinity without obstacles.
  std::uint8_t num_active = 0;  ///< Active CBF constraints (obstacle index or speed limit).
  std::array<std::uint32_t, 2> active{};
  CbfOutcome cbf_outcome = CbfOutcome::kSolved;
  bool new_path = false;       ///< Algorithm 3 offered another path this step.
  bool qp_infeasible = false;  ///< cbf_outcome != kSolved.
  bool at_goal = false;        ///< |x - x_f| < epsilon: Algorithm 1 is done.
  bool zero_command = false;   ///< u_ref = 0: no force (line 8).
  bool invalid_input = false;  ///< Non-finite input: nothing computed, zero force.
};

/// The set-point of a step whose target velocity is `u_target_mps` (u_cbf; u_clf in kClfOnly),
/// with the force constants and the CBF model's look-ahead of `params`.
ForceSetpoint setpoint_of(const GuidanceParams& params, const Eigen::Vector2d& u_target_mps,
                          double heading_rad);

/// Algorithm 1 (haptic feedback generation) for one session: keeps the suggested path and
/// the CBF's buffers, and turns each (state, command, obstacles) into one force. The tree is
/// shared and immutable; a Guidance is used by one thread at a time. step() allocates nothing
/// and never throws.
class Guidance {
 public:
  /// `tree` must hold a path from the start unless params.mode is kDirect (then it may be
  /// null). `expected_obstacles` sizes the CBF's buffers. The suggested path starts at
  /// `first_node`'s branch, or the planner's path when it is kNoNode.
  /// @throws std::invalid_argument for invalid params, a missing tree or one without a path.
  Guidance(const GuidanceParams& params, std::shared_ptr<const planning::PlannedTree> tree,
           const geometry::Pose2& goal, std::size_t expected_obstacles = 64,
           planning::NodeId first_node = planning::kNoNode);

  /// One pass of Algorithm 1's loop, lines 3-12. `obstacles` is every obstacle the CBF must
  /// respect (the map's and the dynamic ones). With CbfModel::kLookahead, Algorithms 1-3 run
  /// at the look-ahead point p of (position, heading), and the QP is filter_lookahead(). When
  /// input.position_m is a prediction of where the robot will be (a far station's set-point),
  /// `measured_pose` is where it is: line 2 (at the goal) is judged there, never on the prediction
  /// (at the guided point: the centre, or the look-ahead point, which is what the CLF brings to the
  /// goal).
  GuidanceOutput step(const GuidanceInput& input, std::span<const MovingCircle> obstacles,
                      const std::optional<geometry::Pose2>& measured_pose = std::nullopt);

  /// Offers a path around obstacles the planner did not know, when they block the suggested
  /// path ahead of the robot at `pose` (PathTracker::reroute; the ring is the CBF's, at the
  /// model's control point). `obstacles` are only those: not the map's, which the planned
  /// paths already keep clear of. Returns the new path's id, or kNoNode when the path stays.
  planning::NodeId reroute(const geometry::Pose2& pose, std::span<const MovingCircle> obstacles);

  /// The robot's pose jumped on purpose (a relocalization): the path tracker finds the robot
  /// on the suggested path again from scratch (PathTracker::relocalized).
  void relocalized() {
    if (tracker_) tracker_->relocalized();
  }

  const GuidanceParams& params() const { return params_; }
  /// Sizes the CBF's buffers for up to `obstacles` obstacles, so step() allocates nothing.
  void reserve_obstacles(std::size_t obstacles) {
    cbf_.reserve(obstacles * (1 + kPredictions));
    predicted_.reserve(obstacles * (1 + kPredictions));
    predicted_of_.reserve(obstacles * kPredictions);
  }
  /// The path tracker; nullptr in kDirect.
  const PathTracker* tracker() const { return tracker_ ? &*tracker_ : nullptr; }

 private:
  /// The point the CBF keeps safe and the CLF steers: the look-ahead point, or the centre.
  Eigen::Vector2d control_point(const Eigen::Vector2d& position_m, double heading_rad) const;

  /// The look-ahead model's QP also keeps clear of where each moving obstacle will be
  /// kPredictions x kPredictionStepS ahead, as the shield does: a unicycle cannot step aside,
  /// so it must start giving way to what comes at it before it is near.
  static constexpr std::size_t kPredictions = 1;
  static constexpr double kPredictionStepS = 0.5;

  GuidanceParams params_;
  Eigen::Vector2d goal_;
  std::optional<PathTracker> tracker_;
  CbfFilter cbf_;
  std::vector<MovingCircle> predicted_;      ///< The obstacles and their predicted positions.
  std::vector<std::uint32_t> predicted_of_;  ///< Each prediction's obstacle index.
};

}  // namespace conav::guidance
