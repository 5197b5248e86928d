#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include <grpcpp/grpcpp.h>

#include "conav/v1/conav.grpc.pb.h"
#include "devices/dds/dds_map_listener.h"

namespace conav::clients {

/// What the map link did, for conav-robot's closing line.
struct MapLinkCounts {
  std::uint64_t uploaded = 0;  ///< Maps the server took.
  std::uint64_t failed = 0;    ///< Uploads it refused or that failed.
};

/// Uploads each new map the listener gets (the robot's /map, from map_server or SLAM) to the
/// server with `api_key`, printing "conav-robot: /map uploaded as map ID (W x H cells, R m)",
/// or why not, until `stop`. Run it on a thread of its own: an upload of a large grid takes a
/// while and never holds the odometry stream.
MapLinkCounts relay_maps(devices::dds::DdsMapListener& maps, v1::CoNav::Stub& stub,
                         const std::string& api_key, const std::atomic<bool>& stop);

}  // namespace conav::clients
