#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "server/core/geometry/map.h"
#include "server/core/guidance/obstacle.h"

namespace conav::sensing {

/// Follows the circles of successive scans to estimate each one's velocity (for the CBF's
/// use_obstacle_velocity): a circle continues the track whose last centre is nearest, within
/// `gate_m` (each track taken once, nearest pairs first); the velocity is the displacement
/// over the time between the scans, smoothed exponentially (`smoothing` of the new one). A
/// track not seen in a scan ends; an unmatched circle starts a new track, at rest.
class ObstacleTracker {
 public:
  explicit ObstacleTracker(double gate_m = 0.5, double smoothing = 0.5)
      : gate_m_(gate_m), smoothing_(smoothing) {}

  /// The tracked obstacles after the scan at `stamp_s` (seconds, increasing), with ids that
  /// stay the same along a track.
  std::vector<std::pair<std::uint32_t, guidance::MovingCircle>> update(
      const std::vector<geometry::Circle>& circles, double stamp_s);

 private:
  struct Track {
    std::uint32_t id;
    guidance::MovingCircle circle;
  };
  double gate_m_;
  double smoothing_;
  std::vector<Track> tracks_;
  double last_stamp_s_ = 0.0;
  std::uint32_t next_id_ = 1;
};

}  // namespace conav::sensing
