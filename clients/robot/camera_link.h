#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include <grpcpp/grpcpp.h>

#include "devices/dds/dds_camera.h"

namespace conav::clients {

/// How much of the camera goes to the server (conav-robot --camera-max-fps, --camera-max-kbps).
struct CameraLinkOptions {
  double max_fps = 15.0;
  double max_kbps = 4000.0;
};

/// What the camera link did, for conav-robot's closing line.
struct CameraLinkCounts {
  std::uint64_t sent = 0;            ///< Frames written to the Camera stream.
  std::uint64_t skipped_rate = 0;    ///< Newer than max_fps allows after the last sent.
  std::uint64_t skipped_budget = 0;  ///< Larger than the bandwidth left for them.
  std::uint64_t streams = 0;         ///< Camera streams opened (1 unless the link broke).
};

/// Sends the camera's frames to the session's Camera stream until `stop`, latest wins: the
/// newest frame goes when the stream has taken the last one, at most max_fps a second and
/// within max_kbps (a token bucket holding at most one second of it); a frame that cannot go
/// now is skipped, never queued, and the next one takes its place. A broken stream is said
/// once and opened again a second later. Run it on a thread of its own: the odometry stream
/// never waits on it.
CameraLinkCounts relay_camera(devices::dds::DdsCamera& camera,
                              const std::shared_ptr<grpc::Channel>& channel,
                              const std::string& session, const std::string& token,
                              const CameraLinkOptions& options, const std::atomic<bool>& stop);

/// conav-robot's closing line about the camera.
void print_camera_counts(const CameraLinkCounts& counts, const devices::dds::DdsCamera& camera);

}  // namespace conav::clients
