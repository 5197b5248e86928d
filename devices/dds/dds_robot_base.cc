#include "devices/dds/dds_robot_base.h"

#include <chrono>
#include <cmath>

#include "devices/dds/ros2_conversions.h"
#include "devices/dds/ros2_entities.h"
#include "ros2_messages.h"

namespace conav::devices::dds {

DdsRobotBase::DdsRobotBase(const std::string& odom_topic, const std::string& cmd_vel_topic,
                           dds_domainid_t domain) {
  participant_ = checked(dds_create_participant(domain, nullptr, nullptr), "participant");
  odom_reader_ = make_ros_reader(
      participant_, make_ros_topic(participant_, &nav_msgs_msg_dds__Odometry__desc, odom_topic),
      false);
  cmd_writer_ = make_ros_writer(
      participant_,
      make_ros_topic(participant_, &geometry_msgs_msg_dds__Twist__desc, cmd_vel_topic));
  thread_ = std::thread([this] { poll(); });
}

DdsRobotBase::~DdsRobotBase() {
  stop_ = true;
  thread_.join();
  command_twist(0.0, 0.0);  // Leave the base stopped.
  dds_delete(participant_);
}

void DdsRobotBase::poll() {
  while (!stop_) {
    take_each<nav_msgs_msg_dds__Odometry_>(odom_reader_, [&](const auto& m) {
      const std::optional<Odometry> o = from_ros(m, std::chrono::steady_clock::now());
      if (!o) {
        ++rejected_;
        return;
      }
      ++accepted_;
      const std::lock_guard lock(mutex_);
      latest_ = o;
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

std::optional<Odometry> DdsRobotBase::latest_odometry() {
  const std::lock_guard lock(mutex_);
  return latest_;
}

void DdsRobotBase::command_twist(double speed_mps, double yaw_rate_radps) {
  const geometry_msgs_msg_dds__Twist_ t =
      twist_of(std::isfinite(speed_mps) ? speed_mps : 0.0,
               std::isfinite(yaw_rate_radps) ? yaw_rate_radps : 0.0);
  dds_write(cmd_writer_, &t);
}

}  // namespace conav::devices::dds
