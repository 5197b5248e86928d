#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <dds/dds.h>

namespace conav::devices::dds {

/// A compressed camera frame as it came, and when (the steady clock).
struct CameraImage {
  std::shared_ptr<const std::string> data;  ///< The JPEG (or PNG) bytes.
  std::string format;                       ///< sensor_msgs/CompressedImage's, e.g. "jpeg".
  double stamp_s = 0;                       ///< header.stamp (Unix s).
  std::chrono::steady_clock::time_point received;
  std::uint64_t seq = 0;  ///< Counts accepted frames from 1.
};

/// Reads sensor_msgs/CompressedImage from a ROS 2 topic over Cyclone DDS, best effort (as
/// image_transport's compressed publisher; it matches reliable publishers too), keeping only
/// the latest: a reader slower than the camera gets the newest frame, never a backlog.
/// Frames without data, larger than `max_bytes` or with a stamp that is not a time are
/// refused and counted.
class DdsCamera {
 public:
  /// @throws std::runtime_error with Cyclone's error when the entities cannot be created.
  explicit DdsCamera(const std::string& topic, std::size_t max_bytes,
                     dds_domainid_t domain = DDS_DOMAIN_DEFAULT);
  ~DdsCamera();
  DdsCamera(const DdsCamera&) = delete;
  DdsCamera& operator=(const DdsCamera&) = delete;

  /// The latest frame newer than `after_seq`, waiting up to `timeout` for one.
  std::optional<CameraImage> wait_newer(std::uint64_t after_seq, std::chrono::milliseconds timeout);

  std::uint64_t accepted() const { return accepted_; }
  std::uint64_t rejected() const { return rejected_; }

 private:
  void poll();

  const std::size_t max_bytes_;
  dds_entity_t participant_ = 0;
  dds_entity_t reader_ = 0;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<CameraImage> latest_;
  std::atomic<std::uint64_t> accepted_{0};
  std::atomic<std::uint64_t> rejected_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace conav::devices::dds
