#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <dds/dds.h>

#include "server/core/geometry/occupancy_grid.h"

namespace conav::devices::dds {

/// The robot's map as map_server and slam_toolbox publish it: nav_msgs/OccupancyGrid on a
/// topic (/map), reliable and transient local, so a map published before we started still
/// comes. No thread: the caller takes what came.
class DdsMapListener {
 public:
  /// @throws std::runtime_error with Cyclone's error when the entities cannot be created.
  explicit DdsMapListener(const std::string& topic, dds_domainid_t domain = DDS_DOMAIN_DEFAULT);
  ~DdsMapListener();
  DdsMapListener(const DdsMapListener&) = delete;
  DdsMapListener& operator=(const DdsMapListener&) = delete;

  /// The newest usable map that came since the last call, if any. A map that cannot be used
  /// is counted, and why kept in last_error().
  std::optional<geometry::OccupancyGrid> take_latest();
  std::uint64_t rejected() const { return rejected_; }
  const std::string& last_error() const { return last_error_; }
  const std::string& topic() const { return topic_; }

 private:
  const std::string topic_;
  dds_entity_t participant_ = 0, reader_ = 0;
  std::uint64_t rejected_ = 0;
  std::string last_error_;
};

}  // namespace conav::devices::dds
