#pragma once

#include "server/core/geometry/pose2.h"

namespace conav::clients {

/// The pose of `p`'s parent in `p`'s frame: compose(p, inverse(p)) is the identity.
geometry::Pose2 inverse(const geometry::Pose2& p);

/// Odometry that drifts as a real base's does, and the localization that corrects it: the
/// reported odom frame slides from the true one by `drift_m_per_m` sideways and
/// `drift_rad_per_m` turned for every metre driven, so the odometry alone (through a fixed
/// origin) puts the robot ever further from where it is, while map -> odom = origin o drift
/// (what a perfect localizer would publish) puts it back.
class DriftingOdometry {
 public:
  DriftingOdometry(geometry::Pose2 origin, double drift_m_per_m, double drift_rad_per_m)
      : origin_(origin), drift_m_(drift_m_per_m), drift_rad_(drift_rad_per_m) {}
  /// The base moved `distance_m` more (its odometry's own integration).
  void travelled(double distance_m) { travelled_m_ += distance_m; }
  /// The reported odometry of a base whose true pose in the true odom frame is `truth`.
  geometry::Pose2 reported(const geometry::Pose2& truth) const;
  /// map -> odom: the reported odom frame in the map.
  geometry::Pose2 map_to_odom() const;
  /// The true pose in the map.
  geometry::Pose2 in_map(const geometry::Pose2& truth) const { return compose(origin_, truth); }
  /// The robot, whose true pose in the true odom frame is `truth`, is carried to `to` in the
  /// map without its wheels turning (a kidnapped robot): its odometry goes on as before, and
  /// map -> odom (the localizer finding it) jumps by as much.
  void kidnap(const geometry::Pose2& truth, const geometry::Pose2& to) {
    origin_ = compose(to, inverse(truth));
  }

 private:
  geometry::Pose2 drift() const {
    return {0.0, drift_m_ * travelled_m_, drift_rad_ * travelled_m_};
  }

  geometry::Pose2 origin_;  ///< The true odom frame in the map (moved by a kidnapping).
  const double drift_m_, drift_rad_;
  double travelled_m_ = 0.0;
};

}  // namespace conav::clients
