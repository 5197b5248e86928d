#pragma once

#include <cstddef>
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

/// Writes one transform (`child`'s pose in `parent`, planar) as a tf2_msgs/TFMessage stamped
/// now (ros_now), as a tf2 broadcaster does, on a writer of /tf or /tf_static.
void write_transform(dds_entity_t writer, const std::string& parent, const std::string& child,
                     double x_m, double y_m, double yaw_rad);

/// A writer as map_server's for /map: reliable, transient local, KEEP_LAST 1 (a reader that
/// comes later still gets the map).
dds_entity_t make_map_writer(dds_entity_t participant, dds_entity_t topic);

/// Takes every sample waiting on `reader` (16 a call, until none is left) and calls
/// `on_sample(const T&)` for each valid one, T being the reader's message type; returns how
/// many were taken. The loans go back before it returns, so `on_sample` must not keep a
/// reference, and must not throw.
template <class T, class OnSample>
std::size_t take_each(dds_entity_t reader, OnSample&& on_sample) {
  constexpr int kBatch = 16;
  std::size_t taken = 0;
  for (;;) {
    void* samples[kBatch] = {nullptr};
    dds_sample_info_t infos[kBatch];
    const dds_return_t n = dds_take(reader, samples, infos, kBatch, kBatch);
    if (n <= 0) return taken;
    for (dds_return_t i = 0; i < n; ++i) {
      if (infos[i].valid_data) on_sample(*static_cast<const T*>(samples[i]));
    }
    dds_return_loan(reader, samples, n);
    taken += static_cast<std::size_t>(n);
    if (n < kBatch) return taken;
  }
}

}  // namespace conav::devices::dds
