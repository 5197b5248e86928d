#include "clients/robot/map_link.h"

#include <chrono>
#include <cstdio>
#include <thread>

#include "clients/common/connection.h"
#include "clients/common/map_transfer.h"
#include "server/core/geometry/distance_field.h"

namespace conav::clients {

MapLinkCounts relay_maps(devices::dds::DdsMapListener& maps, v1::CoNav::Stub& stub,
                         const std::string& api_key, const std::atomic<bool>& stop) {
  MapLinkCounts counts;
  std::uint64_t rejected = 0;
  while (!stop) {
    if (maps.rejected() != rejected) {
      rejected = maps.rejected();
      std::fprintf(stderr, "conav-robot: %s map refused: %s\n", maps.topic().c_str(),
                   maps.last_error().c_str());
    }
    if (std::optional<geometry::OccupancyGrid> grid = maps.take_latest()) {
      const std::uint32_t w = grid->width, h = grid->height;
      const double resolution = grid->resolution_m;
      try {
        geometry::Map map;
        map.grid = std::make_shared<geometry::DistanceField>(std::move(*grid));
        map.bounds = map.grid->grid().extent();
        grpc::ClientContext ctx;
        add_api_key(ctx, api_key);
        const std::string id = upload_map(stub, ctx, map, maps.topic()).map_id();
        ++counts.uploaded;
        std::printf("conav-robot: %s uploaded as map %s (%u x %u cells, %g m)\n",
                    maps.topic().c_str(), id.c_str(), w, h, resolution);
        std::fflush(stdout);
      } catch (const std::exception& e) {
        ++counts.failed;
        std::fprintf(stderr, "conav-robot: %s not uploaded: %s\n", maps.topic().c_str(), e.what());
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return counts;
}

}  // namespace conav::clients
