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

/// What a base takes on cmd_vel: a LIMO's driver (and Humble's diff_drive_controller) an
/// unstamped Twist; Jazzy's diff_drive_controller only a TwistStamped, whose header.stamp it
/// judges the command's age by.
enum class CmdVelType { kTwist, kTwistStamped };

/// A ROS 2 base over Cyclone DDS, as a LIMO's driver speaks it: reads nav_msgs/Odometry from
/// `odom_topic` (best effort, which matches reliable and best-effort publishers alike) and
/// writes geometry_msgs/Twist or TwistStamped to `cmd_vel_topic` (RELIABLE, KEEP_LAST 10: ROS
/// 2's default). Topic names are ROS names ("/odom"); DDS sees "rt/odom". The domain and the
/// network come from CYCLONEDDS_URI (deploy/cyclonedds.xml is loopback only). Odometry
/// samples with non-finite values are refused and counted.
class DdsRobotBase final : public RobotBase {
 public:
  struct Options {
    std::string odom_topic = "/odom";
    std::string cmd_vel_topic = "/cmd_vel";
    CmdVelType cmd_vel_type = CmdVelType::kTwist;
    /// A TwistStamped's header.frame_id (stamps are the system clock's: the robot's).
    std::string base_frame = "base_link";
    dds_domainid_t domain = DDS_DOMAIN_DEFAULT;
  };
  /// @throws std::runtime_error with Cyclone's error when the entities cannot be created.
  explicit DdsRobotBase(Options options);
  ~DdsRobotBase() override;
  DdsRobotBase(const DdsRobotBase&) = delete;
  DdsRobotBase& operator=(const DdsRobotBase&) = delete;

  std::optional<Odometry> latest_odometry() override;
  void command_twist(double speed_mps, double yaw_rate_radps) override;

  std::uint64_t accepted() const { return accepted_; }
  std::uint64_t rejected() const { return rejected_; }

 private:
  void poll();

  const Options options_;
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
