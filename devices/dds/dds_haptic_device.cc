#include "devices/dds/dds_haptic_device.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "devices/dds/dds_robot_base.h"
#include "ros2_messages.h"

namespace conav::devices::dds {

namespace {

dds_entity_t check(dds_entity_t e, const char* what) {
  if (e < 0)
    throw std::runtime_error(std::string("DDS: cannot create ") + what + ": " + dds_strretcode(e));
  return e;
}

}  // namespace

DdsHapticDevice::DdsHapticDevice(const std::string& pose_topic, const std::string& force_topic,
                                 dds_domainid_t domain) {
  participant_ = check(dds_create_participant(domain, nullptr, nullptr), "participant");
  const dds_entity_t pose =
      check(dds_create_topic(participant_, &geometry_msgs_msg_dds__PoseStamped__desc,
                             dds_topic_name(pose_topic).c_str(), nullptr, nullptr),
            "pose topic");
  const dds_entity_t force =
      check(dds_create_topic(participant_, &geometry_msgs_msg_dds__WrenchStamped__desc,
                             dds_topic_name(force_topic).c_str(), nullptr, nullptr),
            "force topic");
  dds_qos_t* rq = dds_create_qos();
  dds_qset_reliability(rq, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(rq, DDS_HISTORY_KEEP_LAST, 5);
  pose_reader_ = check(dds_create_reader(participant_, pose, rq, nullptr), "pose reader");
  dds_delete_qos(rq);
  dds_qos_t* wq = dds_create_qos();
  dds_qset_reliability(wq, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(wq, DDS_HISTORY_KEEP_LAST, 10);
  force_writer_ = check(dds_create_writer(participant_, force, wq, nullptr), "force writer");
  dds_delete_qos(wq);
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
    void* samples[8] = {nullptr};
    dds_sample_info_t infos[8];
    const dds_return_t n = dds_take(pose_reader_, samples, infos, 8, 8);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto* m = static_cast<const geometry_msgs_msg_dds__PoseStamped_*>(samples[i]);
      const Eigen::Vector3d p(m->pose.position.x, m->pose.position.y, m->pose.position.z);
      if (!p.allFinite() || p.cwiseAbs().maxCoeff() > 1.0) {
        ++rejected_;
        continue;
      }
      ++accepted_;
      const std::lock_guard lock(mutex_);
      latest_ = StylusSample{p, false, std::chrono::steady_clock::now()};
    }
    if (n > 0) dds_return_loan(pose_reader_, samples, n);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

std::optional<StylusSample> DdsHapticDevice::latest_sample() {
  const std::lock_guard lock(mutex_);
  return latest_;
}

void DdsHapticDevice::command_force(const Eigen::Vector3d& force_n) {
  const Eigen::Vector3d f = force_n.allFinite() ? force_n : Eigen::Vector3d::Zero();
  geometry_msgs_msg_dds__WrenchStamped_ w{};
  w.header.frame_id = const_cast<char*>("stylus");
  w.wrench.force.x = f.x();
  w.wrench.force.y = f.y();
  w.wrench.force.z = f.z();
  dds_write(force_writer_, &w);
}

}  // namespace conav::devices::dds
