#include "devices/dds/dds_haptic_device.h"

#include "devices/dds/ros2_conversions.h"

#include <chrono>
#include <cmath>

#include "devices/dds/ros2_entities.h"
#include "ros2_messages.h"

namespace conav::devices::dds {

DdsHapticDevice::DdsHapticDevice(const std::string& pose_topic, const std::string& force_topic,
                                 dds_domainid_t domain) {
  participant_ = checked(dds_create_participant(domain, nullptr, nullptr), "participant");
  pose_reader_ = make_ros_reader(
      participant_,
      make_ros_topic(participant_, &geometry_msgs_msg_dds__PoseStamped__desc, pose_topic), false);
  force_writer_ = make_ros_writer(
      participant_,
      make_ros_topic(participant_, &geometry_msgs_msg_dds__WrenchStamped__desc, force_topic));
  waitset_ = checked(dds_create_waitset(participant_), "waitset");
  const dds_entity_t data =
      checked(dds_create_readcondition(pose_reader_, DDS_ANY_STATE), "read condition");
  checked(dds_waitset_attach(waitset_, data, 0), "waitset attach");
  thread_ = std::thread([this] { poll(); });
}

DdsHapticDevice::~DdsHapticDevice() {
  stop_ = true;
  thread_.join();
  command_force(Eigen::Vector3d::Zero());  // Leave the stylus free.
  dds_delete(participant_);
}

void DdsHapticDevice::poll() {
  while (!stop_) {
    // Wakes on data; the timeout only bounds how late stop_ is seen.
    dds_waitset_wait(waitset_, nullptr, 0, DDS_MSECS(50));
    take_each<geometry_msgs_msg_dds__PoseStamped_>(pose_reader_, [&](const auto& m) {
      const Eigen::Vector3d p(m.pose.position.x, m.pose.position.y, m.pose.position.z);
      if (!p.allFinite() || p.cwiseAbs().maxCoeff() > 1.0) {
        ++rejected_;
        return;
      }
      ++accepted_;
      signal_.publish(StylusSample{p, false, std::chrono::steady_clock::now()});
    });
  }
}

std::optional<StylusSample> DdsHapticDevice::latest_sample() { return signal_.latest(); }

std::optional<StylusSample> DdsHapticDevice::wait_for_sample(
    std::chrono::steady_clock::time_point after, std::chrono::milliseconds timeout) {
  return signal_.wait_newer(after, timeout);
}

void DdsHapticDevice::command_force(const Eigen::Vector3d& force_n) {
  const Eigen::Vector3d f = force_n.allFinite() ? force_n : Eigen::Vector3d::Zero();
  geometry_msgs_msg_dds__WrenchStamped_ w{};
  w.header.frame_id = const_cast<char*>("stylus");
  w.header.stamp = ros_now();
  w.wrench.force.x = f.x();
  w.wrench.force.y = f.y();
  w.wrench.force.z = f.z();
  dds_write(force_writer_, &w);
}

}  // namespace conav::devices::dds
