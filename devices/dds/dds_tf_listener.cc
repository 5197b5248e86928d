#include "devices/dds/dds_tf_listener.h"

#include <chrono>
#include <cmath>

#include "devices/dds/ros2_conversions.h"
#include "devices/dds/ros2_entities.h"
#include "ros2_messages.h"

namespace conav::devices::dds {
namespace {

std::string frame_name(const char* f) {
  const std::string s = f == nullptr ? "" : f;
  return !s.empty() && s[0] == '/' ? s.substr(1) : s;
}

}  // namespace

DdsTfListener::DdsTfListener(Frames frames, dds_domainid_t domain) : frames_(std::move(frames)) {
  participant_ = checked(dds_create_participant(domain, nullptr, nullptr), "participant");
  try {
    tf_reader_ = make_ros_reader(
        participant_, make_ros_topic(participant_, &tf2_msgs_msg_dds__TFMessage__desc, "/tf"),
        false);
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 100);
    static_reader_ =
        checked(dds_create_reader(
                    participant_,
                    make_ros_topic(participant_, &tf2_msgs_msg_dds__TFMessage__desc, "/tf_static"),
                    q, nullptr),
                "reader");
    dds_delete_qos(q);
  } catch (...) {
    dds_delete(participant_);
    throw;
  }
  thread_ = std::thread([this] { poll(); });
}

DdsTfListener::~DdsTfListener() {
  stop_ = true;
  thread_.join();
  dds_delete(participant_);
}

template <class Message>
void DdsTfListener::take(dds_entity_t reader, bool is_static) {
  take_each<Message>(reader, [&](const Message& m) {
    const auto now = std::chrono::steady_clock::now();
    for (std::uint32_t i = 0; i < m.transforms._length; ++i) {
      const auto& t = m.transforms._buffer[i];
      const std::string parent = frame_name(t.header.frame_id);
      const std::string child = frame_name(t.child_frame_id);
      const bool is_map_odom = parent == frames_.map && child == frames_.odom;
      const bool is_odom_base = parent == frames_.odom && child == frames_.base;
      if (!is_map_odom && !is_odom_base) continue;  // Someone else's frames.
      const auto& q = t.transform.rotation;
      const double norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
      const geometry::Pose2 pose{t.transform.translation.x, t.transform.translation.y, yaw_of(q)};
      if (!pose.is_finite() || !(norm > 0.5 && norm < 1.5)) {
        ++rejected_;
        continue;
      }
      ++accepted_;
      const std::lock_guard lock(mutex_);
      (is_map_odom ? map_odom_ : odom_base_) = TimedTransform{pose, now, is_static};
    }
  });
}

void DdsTfListener::poll() {
  while (!stop_) {
    take<tf2_msgs_msg_dds__TFMessage_>(static_reader_, true);
    take<tf2_msgs_msg_dds__TFMessage_>(tf_reader_, false);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

std::optional<TimedTransform> DdsTfListener::map_odom() const {
  const std::lock_guard lock(mutex_);
  return map_odom_;
}

std::optional<TimedTransform> DdsTfListener::odom_base() const {
  const std::lock_guard lock(mutex_);
  return odom_base_;
}

}  // namespace conav::devices::dds
