#include "devices/dds/ros2_entities.h"

#include <stdexcept>

#include "devices/dds/ros2_conversions.h"
#include "ros2_messages.h"

namespace conav::devices::dds {

std::string dds_topic_name(const std::string& ros_topic) {
  return "rt" + (ros_topic.empty() || ros_topic[0] != '/' ? "/" + ros_topic : ros_topic);
}

dds_entity_t checked(dds_entity_t entity, const char* what) {
  if (entity < 0) {
    throw std::runtime_error(std::string("DDS: cannot create ") + what + ": " +
                             dds_strretcode(entity));
  }
  return entity;
}

dds_entity_t make_ros_topic(dds_entity_t participant, const dds_topic_descriptor_t* type,
                            const std::string& ros_topic) {
  return checked(
      dds_create_topic(participant, type, dds_topic_name(ros_topic).c_str(), nullptr, nullptr),
      "topic");
}

dds_entity_t make_ros_writer(dds_entity_t participant, dds_entity_t topic) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 10);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  const dds_entity_t w = dds_create_writer(participant, topic, q, nullptr);
  dds_delete_qos(q);
  return checked(w, "writer");
}

void write_transform(dds_entity_t writer, const std::string& parent, const std::string& child,
                     double x_m, double y_m, double yaw_rad) {
  geometry_msgs_msg_dds__TransformStamped_ t{};
  t.header.stamp = ros_now();
  t.header.frame_id = const_cast<char*>(parent.c_str());  // Cyclone only reads them.
  t.child_frame_id = const_cast<char*>(child.c_str());
  t.transform.translation.x = x_m;
  t.transform.translation.y = y_m;
  t.transform.rotation = quaternion_of(yaw_rad);
  tf2_msgs_msg_dds__TFMessage_ m{};
  m.transforms._buffer = &t;
  m.transforms._length = m.transforms._maximum = 1;
  m.transforms._release = false;  // Borrowed.
  dds_write(writer, &m);
}

dds_entity_t make_map_writer(dds_entity_t participant, dds_entity_t topic) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  const dds_entity_t w = dds_create_writer(participant, topic, q, nullptr);
  dds_delete_qos(q);
  return checked(w, "writer");
}

dds_entity_t make_ros_reader(dds_entity_t participant, dds_entity_t topic, bool reliable) {
  dds_qos_t* q = dds_create_qos();
  if (reliable) {
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 10);
  } else {
    dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 5);
  }
  const dds_entity_t r = dds_create_reader(participant, topic, q, nullptr);
  dds_delete_qos(q);
  return checked(r, "reader");
}

}  // namespace conav::devices::dds
