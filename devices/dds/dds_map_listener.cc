#include "devices/dds/dds_map_listener.h"

#include <stdexcept>

#include "devices/dds/ros2_conversions.h"
#include "devices/dds/ros2_entities.h"
#include "ros2_messages.h"

namespace conav::devices::dds {

DdsMapListener::DdsMapListener(const std::string& topic, dds_domainid_t domain) : topic_(topic) {
  participant_ = checked(dds_create_participant(domain, nullptr, nullptr), "participant");
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);  // Only the newest map matters.
  try {
    reader_ =
        checked(dds_create_reader(
                    participant_,
                    make_ros_topic(participant_, &nav_msgs_msg_dds__OccupancyGrid__desc, topic), q,
                    nullptr),
                "reader");
  } catch (...) {
    dds_delete_qos(q);
    dds_delete(participant_);
    throw;
  }
  dds_delete_qos(q);
}

DdsMapListener::~DdsMapListener() { dds_delete(participant_); }

std::optional<geometry::OccupancyGrid> DdsMapListener::take_latest() {
  std::optional<geometry::OccupancyGrid> latest;
  take_each<nav_msgs_msg_dds__OccupancyGrid_>(reader_, [&](const auto& m) {
    try {
      latest = grid_of(m);
    } catch (const std::invalid_argument& e) {
      ++rejected_;
      last_error_ = e.what();
    }
  });
  return latest;
}

}  // namespace conav::devices::dds
