#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <dds/dds.h>

#include "devices/api/haptic_device.h"
#include "devices/api/sample_signal.h"

namespace conav::devices::dds {

/// A haptic device over Cyclone DDS, as ROS 2 Geomagic Touch drivers speak: reads the stylus
/// from geometry_msgs/PoseStamped on `pose_topic` (best effort) and writes the force as
/// geometry_msgs/WrenchStamped on `force_topic` (RELIABLE, KEEP_LAST 10). Poses with
/// non-finite or implausible (> 1 m) positions are refused and counted. Samples are taken as
/// they arrive (a waitset on the reader's data), not on a polling tick.
class DdsHapticDevice final : public HapticDevice {
 public:
  /// @throws std::runtime_error with Cyclone's error when the entities cannot be created.
  DdsHapticDevice(const std::string& pose_topic = "/phantom/pose",
                  const std::string& force_topic = "/phantom/force_feedback",
                  dds_domainid_t domain = DDS_DOMAIN_DEFAULT);
  ~DdsHapticDevice() override;
  DdsHapticDevice(const DdsHapticDevice&) = delete;
  DdsHapticDevice& operator=(const DdsHapticDevice&) = delete;

  std::optional<StylusSample> latest_sample() override;
  std::optional<StylusSample> wait_for_sample(std::chrono::steady_clock::time_point after,
                                              std::chrono::milliseconds timeout) override;
  void command_force(const Eigen::Vector3d& force_n) override;

  std::uint64_t accepted() const { return accepted_; }
  std::uint64_t rejected() const { return rejected_; }

 private:
  void poll();

  dds_entity_t participant_ = 0;
  dds_entity_t pose_reader_ = 0;
  dds_entity_t force_writer_ = 0;
  dds_entity_t waitset_ = 0;
  SampleSignal signal_;
  std::atomic<std::uint64_t> accepted_{0};
  std::atomic<std::uint64_t> rejected_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace conav::devices::dds
