#include "devices/dds/dds_robot_base.h"

#include <chrono>
#include <cmath>

#include "devices/dds/ros2_conversions.h"
#include "devices/dds/ros2_entities.h"
#include "ros2_messages.h"

namespace conav::devices::dds {

DdsRobotBase::DdsRobotBase(Options options) : options_(std::move(options)) {
  participant_ = checked(dds_create_participant(options_.domain, nullptr, nullptr), "participant");
  try {
    odom_reader_ = make_ros_reader(
        participant_,
        make_ros_topic(participant_, &nav_msgs_msg_dds__Odometry__desc, options_.odom_topic),
        false);
    const dds_topic_descriptor_t* cmd_type = options_.cmd_vel_type == CmdVelType::kTwistStamped
                                                 ? &geometry_msgs_msg_dds__TwistStamped__desc
                                                 : &geometry_msgs_msg_dds__Twist__desc;
    cmd_writer_ = make_ros_writer(participant_,
                                  make_ros_topic(participant_, cmd_type, options_.cmd_vel_topic));
  } catch (...) {
    dds_delete(participant_);
    throw;
  }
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
  const double v = std::isfinite(speed_mps) ? speed_mps : 0.0;
  const double w = std::isfinite(yaw_rate_radps) ? yaw_rate_radps : 0.0;
  if (options_.cmd_vel_type == CmdVelType::kTwistStamped) {
    const geometry_msgs_msg_dds__TwistStamped_ t = twist_stamped_of(v, w, options_.base_frame);
    dds_write(cmd_writer_, &t);
  } else {
    const geometry_msgs_msg_dds__Twist_ t = twist_of(v, w);
    dds_write(cmd_writer_, &t);
  }
}

}  // namespace conav::devices::dds
