#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <dds/dds.h>

#include "devices/api/robot_base.h"
#include "server/core/sensing/scan_circles.h"

namespace conav::devices::dds {

/// A scan and when it arrived (the steady clock: scans are placed with the odometry of that
/// moment, which is how a client without TF's time travel can place them).
struct ReceivedScan {
  sensing::LaserScan scan;
  DeviceTime received;
  std::uint64_t seq = 0;  ///< Counts accepted scans from 1.
};

/// Reads sensor_msgs/LaserScan from a ROS 2 topic ("/scan") over Cyclone DDS, best effort
/// (the sensor-data QoS lidar drivers publish with; it matches reliable publishers too).
/// Scans whose geometry is unusable (from_ros) are refused and counted.
class DdsLaserScanner {
 public:
  /// @throws std::runtime_error with Cyclone's error when the entities cannot be created.
  explicit DdsLaserScanner(const std::string& scan_topic = "/scan",
                           dds_domainid_t domain = DDS_DOMAIN_DEFAULT);
  ~DdsLaserScanner();
  DdsLaserScanner(const DdsLaserScanner&) = delete;
  DdsLaserScanner& operator=(const DdsLaserScanner&) = delete;

  /// The latest scan newer than `after_seq`, waiting up to `timeout` for one; nothing when
  /// none came (a consumer slower than the laser gets the latest, never a backlog).
  std::optional<ReceivedScan> wait_newer(std::uint64_t after_seq,
                                         std::chrono::milliseconds timeout);

  std::uint64_t accepted() const { return accepted_; }
  std::uint64_t rejected() const { return rejected_; }

 private:
  void poll();

  dds_entity_t participant_ = 0;
  dds_entity_t reader_ = 0;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<ReceivedScan> latest_;
  std::atomic<std::uint64_t> accepted_{0};
  std::atomic<std::uint64_t> rejected_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace conav::devices::dds
