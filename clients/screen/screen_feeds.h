#pragma once

#include <array>
#include <atomic>
#include <memory>
#include <mutex>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "clients/common/session_stream_loop.h"
#include "clients/screen/latest_frame.h"

namespace conav::clients {

/// What the pilot's screen shows comes from the session's own streams, read with the
/// station's session credentials through run_session_stream (reopened after a break, given up
/// when the server refuses the credentials for good; returns its status then).

/// The robot's camera: WatchCamera until `stop`, each frame replacing the last in `latest`.
grpc::Status watch_camera(const std::shared_ptr<grpc::Channel>& channel, const SessionLogin& login,
                          LatestFrame& latest, const std::atomic<bool>& stop);

/// The suggested path and the robot's pose, as the session's Watch stream says them (5 a
/// second), for --screen-show-path's overlay. Thread-safe.
class WatchedPath {
 public:
  struct Pose {
    double x = 0.0, y = 0.0, yaw = 0.0;
  };
  void set_path(std::vector<std::array<double, 2>> path);
  void set_robot(Pose robot);
  /// The path in the robot's frame (x ahead, y to the left, metres), nearest part first,
  /// cut where it leaves `range_m` of the robot; empty without a path.
  std::vector<std::array<double, 2>> ahead(double range_m) const;

 private:
  mutable std::mutex mutex_;
  std::vector<std::array<double, 2>> path_;  ///< Map frame, start to goal.
  Pose robot_;
};

/// Keeps `path` up to date from the session's Watch stream until `stop`.
grpc::Status watch_path(const std::shared_ptr<grpc::Channel>& channel, const SessionLogin& login,
                        WatchedPath& path, const std::atomic<bool>& stop);

}  // namespace conav::clients
