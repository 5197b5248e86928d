#include "devices/dds/dds_robot_base.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "devices/dds/ros2_conversions.h"
#include "ros2_messages.h"

namespace conav::devices::dds {

namespace {

dds_entity_t check(dds_entity_t e, const char* what) {
  if (e < 0)
    throw std::runtime_error(std::string("DDS: cannot create ") + what + ": " + dds_strretcode(e));
  return e;
}

}  // namespace

std::string dds_topic_name(const std::string& ros_topic) {
  return "rt" + (ros_topic.empty() || ros_topic[0] != '/' ? "/" + ros_topic : ros_topic);
}

DdsRobotBase::DdsRobotBase(const std::string& odom_topic, const std::string& cmd_vel_topic,
                           dds_domainid_t domain) {
  participant_ = check(dds_create_participant(domain, nullptr, nullptr), "participant");
  const dds_entity_t odom =
      check(dds_create_topic(participant_, &nav_msgs_msg_dds__Odometry__desc,
                             dds_topic_name(odom_topic).c_str(), nullptr, nullptr),
            "odom topic");
  const dds_entity_t cmd =
      check(dds_create_topic(participant_, &geometry_msgs_msg_dds__Twist__desc,
                             dds_topic_name(cmd_vel_topic).c_str(), nullptr, nullptr),
            "cmd_vel topic");
  dds_qos_t* rq = dds_create_qos();
  dds_qset_reliability(rq, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(rq, DDS_HISTORY_KEEP_LAST, 5);
  odom_reader_ = check(dds_create_reader(participant_, odom, rq, nullptr), "odom reader");
  dds_delete_qos(rq);
  dds_qos_t* wq = dds_create_qos();
  dds_qset_reliability(wq, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(wq, DDS_HISTORY_KEEP_LAST, 10);
  dds_qset_durability(wq, DDS_DURABILITY_VOLATILE);
  cmd_writer_ = check(dds_create_writer(participant_, cmd, wq, nullptr), "cmd_vel writer");
  dds_delete_qos(wq);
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
    void* samples[8] = {nullptr};
    dds_sample_info_t infos[8];
    const dds_return_t n = dds_take(odom_reader_, samples, infos, 8, 8);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto* m = static_cast<const nav_msgs_msg_dds__Odometry_*>(samples[i]);
      const std::optional<Odometry> o = from_ros(*m, std::chrono::steady_clock::now());
      if (!o) {
        ++rejected_;
        continue;
      }
      ++accepted_;
      const std::lock_guard lock(mutex_);
      latest_ = o;
    }
    if (n > 0) dds_return_loan(odom_reader_, samples, n);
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
