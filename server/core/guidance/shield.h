#pragma once

#include <optional>
#include <span>
#include <vector>

#include "server/core/geometry/pose2.h"
#include "server/core/guidance/backup_check.h"
#include "server/core/guidance/cbf_filter.h"
#include "server/core/guidance/guidance_params.h"
#include "server/core/guidance/lookahead.h"
#include "server/core/guidance/obstacle.h"

namespace conav::guidance {

/// What the shield let through.
struct ShieldResult {
  Twist twist;            ///< The command that drives the robot.
  bool shielded = false;  ///< It differs from the pilot's (beyond the robot's own limits).
};

/// The safety shield (off by default: GuidanceParams::shield): the pilot's unicycle command is
/// filtered by the guidance's CBF at the robot's latest pose before it becomes a drive command,
/// so a pilot who ignores the force still cannot drive into what the CBF knows. The nominal
/// is the pilot's command, not u_clf: the shield changes the least it must.
///  - kLookahead: the command, clamped to |v| <= max_speed, |omega| <= max_yaw_rate (what the
///    base does anyway), is p's velocity R(theta) [v, l omega]; filter_lookahead() projects it
///    onto the safe set and lookahead_twist() maps the answer back, so turning is shielded too.
///  - kPoint: h of eq. (7) at the centre changes only with v (h' = 2 (x - o)^T e(theta) v), so
///    each obstacle bounds v from one side; v is clamped into the bounds and omega passes.
/// When no command within the robot's limits satisfies every constraint (an obstacle closing
/// in faster than the robot can give way), the look-ahead shield does as much of the escape
/// as the limits allow; when none satisfies them at all, and for the point model, the robot
/// stops (which keeps every static obstacle's h where it is). Allocates only when the obstacle list
/// outgrows its buffers.
class Shield {
 public:
  /// @throws std::invalid_argument for invalid params.
  explicit Shield(const GuidanceParams& params, std::size_t expected_obstacles = 64);

  /// `now` is the robot's measured twist (the look-ahead model's braking margin).
  ShieldResult filter(const geometry::Pose2& pose, double speed_mps, double yaw_rate_radps,
                      std::span<const MovingCircle> obstacles, const Twist& now = {});
  /// Sizes the buffers so that filter() allocates nothing for up to `obstacles` obstacles.
  void reserve_obstacles(std::size_t obstacles) {
    cbf_.reserve(obstacles * (1 + kPredictions));
    predicted_.reserve(obstacles * (1 + kPredictions));
    near_.reserve(obstacles);
  }

  /// A moving obstacle also stands where it will be this far ahead at its present velocity
  /// (the look-ahead model): a unicycle must leave a moving obstacle's way before it comes,
  /// since it cannot step aside once it is there.
  static constexpr std::size_t kPredictions = 2;
  static constexpr double kPredictionStepS = 0.5;

 private:
  /// The look-ahead model's second check: `cbf_twist` if, held briefly, it leaves a backup
  /// manoeuvre that keeps clear with the base's accelerations (backup_margin); else the
  /// command that leaves the best way out. A velocity-level barrier cannot know that a
  /// commanded reversal takes the base a second; this does.
  Twist with_a_way_out(const geometry::Pose2& pose, const Twist& measured, const Twist& cbf_twist,
                       std::span<const MovingCircle> obstacles);

  CbfModel model_;
  CbfFilter cbf_;
  std::vector<MovingCircle> predicted_;  ///< The obstacles and their predicted positions.
  std::vector<MovingCircle> near_;       ///< Those the way-out check looks at.
  BackupParams backup_;
  bool escaping_ = false;             ///< The way-out check overrules the CBF.
  std::optional<Twist> last_escape_;  ///< What it chose last, while it does.
};

}  // namespace conav::guidance
