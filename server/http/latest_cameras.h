#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

namespace conav::http {

/// The latest camera frame of each session, for the operator page (beside the map): put by
/// the service's camera hook on gRPC's threads, read by the page's connections. At most
/// `max_fps` a second are kept for each session (the page shows a view of the scene; the
/// pilot's own screen is the station's, at the camera's full rate). A frame older than
/// kForget (its camera stopped, its session closed) is dropped at the next put, so memory
/// stays one frame for each session whose camera is live. Thread-safe.
class LatestCameras {
 public:
  static constexpr std::chrono::seconds kForget{30};
  struct Frame {
    std::uint64_t number = 0;  ///< Counts frames kept for any session, from 1.
    double image_stamp_s = 0.0;
    std::shared_ptr<const std::string> jpeg;
  };

  explicit LatestCameras(double max_fps = 10.0) : min_gap_(1.0 / max_fps) {}

  /// A session's new frame, kept unless one was kept less than 1 / max_fps ago.
  void put(const std::string& session_id, std::string_view jpeg, double image_stamp_s,
           std::chrono::steady_clock::time_point now = std::chrono::steady_clock::now());
  std::optional<Frame> latest(const std::string& session_id) const;

 private:
  struct Kept {
    Frame frame;
    std::chrono::steady_clock::time_point at;
  };
  const std::chrono::duration<double> min_gap_;
  mutable std::mutex mutex_;
  std::map<std::string, Kept, std::less<>> kept_;
  std::uint64_t number_ = 0;
};

}  // namespace conav::http
