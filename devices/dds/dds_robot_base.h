#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <dds/dds.h>

#include "devices/api/robot_base.h"

namespace conav::devices::dds {

/// A ROS 2 base over Cyclone DDS, as a LIMO's driver speaks it: reads nav_msgs/Odometry from
/// `odom_topic` (best effort, which matches reliable and best-effort publishers alike) and
/// writes geometry_msgs/Twist to `cmd_vel_topic` (RELIABLE, KEEP_LAST 10: ROS 2's default).
/// Topic names are ROS names ("/odom"); DDS sees "rt/odom". The domain and the network come
/// from CYCLONEDDS_URI (deploy/cyclonedds.xml is loopback only). Odometry samples with
/// non-finite values are refused and counted.
class DdsRobotBase final : public RobotBase {
 public:
  /// @throws std::runtime_error with Cyclone's error when the entities cannot be created.
  DdsRobotBase(const std::string& odom_topic = "/odom",
               const std::string& cmd_vel_topic = "/cmd_vel",
               dds_domainid_t domain = DDS_DOMAIN_DEFAULT);
  ~DdsRobotBase() override;
  DdsRobotBase(const DdsRobotBase&) = delete;
  DdsRobotBase& operator=(const DdsRobotBase&) = delete;

  std::optional<Odometry> latest_odometry() override;
  void command_twist(double speed_mps, double yaw_rate_radps) override;

  std::uint64_t accepted() const { return accepted_; }
  std::uint64_t rejected() const { return rejected_; }

 private:
  void poll();

  dds_entity_t participant_ = 0;
  dds_entity_t odom_reader_ = 0;
  dds_entity_t cmd_writer_ = 0;
  std::mutex mutex_;
  std::optional<Odometry> latest_;
  std::atomic<std::uint64_t> accepted_{0};
  std::atomic<std::uint64_t> rejected_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace conav::devices::dds
