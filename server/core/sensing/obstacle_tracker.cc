#include "server/core/sensing/obstacle_tracker.h"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace conav::sensing {

std::vector<std::pair<std::uint32_t, guidance::MovingCircle>> ObstacleTracker::update(
    const std::vector<geometry::Circle>& circles, double stamp_s) {
  const double dt = stamp_s - last_stamp_s_;
  // Every (distance, circle, track) pair within the gate, nearest first.
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t c = 0; c < circles.size(); ++c) {
    for (std::size_t t = 0; t < tracks_.size(); ++t) {
      const double d = (circles[c].center - tracks_[t].circle.center).norm();
      if (d <= gate_m_) pairs.emplace_back(d, c, t);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<int> track_of(circles.size(), -1);
  std::vector<bool> taken(tracks_.size(), false);
  for (const auto& [d, c, t] : pairs) {
    if (track_of[c] >= 0 || taken[t]) continue;
    track_of[c] = static_cast<int>(t);
    taken[t] = true;
  }
  std::vector<Track> next;
  std::vector<std::pair<std::uint32_t, guidance::MovingCircle>> out;
  for (std::size_t c = 0; c < circles.size(); ++c) {
    Track k{next_id_, {circles[c].center, circles[c].radius_m, Eigen::Vector2d::Zero()}};
    if (track_of[c] >= 0) {
      const Track& old = tracks_[static_cast<std::size_t>(track_of[c])];
      k.id = old.id;
      k.circle.velocity_mps = old.circle.velocity_mps;
      if (dt > 1e-6) {
        const Eigen::Vector2d v = (circles[c].center - old.circle.center) / dt;
        k.circle.velocity_mps = smoothing_ * v + (1.0 - smoothing_) * old.circle.velocity_mps;
      }
    } else {
      ++next_id_;
    }
    next.push_back(k);
    out.emplace_back(k.id, k.circle);
  }
  tracks_ = std::move(next);
  last_stamp_s_ = stamp_s;
  return out;
}

}  // namespace conav::sensing
