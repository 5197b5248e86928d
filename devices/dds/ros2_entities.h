#pragma once

#include <string>

#include <dds/dds.h>

namespace conav::devices::dds {

/// "rt" + a ROS topic name ("/odom" -> "rt/odom").
std::string dds_topic_name(const std::string& ros_topic);

/// @throws std::runtime_error "DDS: cannot create WHAT: reason" for a negative entity.
dds_entity_t checked(dds_entity_t entity, const char* what);

/// A topic for a ROS 2 topic name.
dds_entity_t make_ros_topic(dds_entity_t participant, const dds_topic_descriptor_t* type,
                            const std::string& ros_topic);

/// ROS 2's default QoS: RELIABLE, KEEP_LAST 10, VOLATILE.
dds_entity_t make_ros_writer(dds_entity_t participant, dds_entity_t topic);
/// RELIABLE as ROS 2's default; best effort (KEEP_LAST 5) also matches sensor-data publishers.
dds_entity_t make_ros_reader(dds_entity_t participant, dds_entity_t topic, bool reliable);

}  // namespace conav::devices::dds
