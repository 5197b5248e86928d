#include "clients/station/station_device.h"

#include <cstdio>

namespace conav::clients {

StationDevice open_device(const DeviceChoice& choice) {
  StationDevice d;
  if (choice.kind == "dds") {
    auto dds =
        std::make_unique<devices::dds::DdsHapticDevice>(choice.pose_topic, choice.force_topic);
    d.dds = dds.get();
    d.device = std::move(dds);
  } else if (choice.kind == "udp") {
    auto udp = std::make_unique<devices::udp::UdpHapticDevice>(choice.udp_listen, "");
    d.udp = udp.get();
    std::printf("conav-station: udp listening on %u\n", udp->local_port());
    std::fflush(stdout);
    d.device = std::move(udp);
  } else {
    auto sim = std::make_unique<devices::SimHapticDevice>(devices::SimHapticDevice::Params{});
    d.sim = sim.get();
    d.device = std::move(sim);
  }
  return d;
}

std::uint64_t StationDevice::refused() const {
  if (udp != nullptr) {
    const auto n = udp->counts();
    return n.malformed + n.reordered + n.stale;
  }
  return dds != nullptr ? dds->rejected() : 0;
}

void StationDevice::report_refused() const {
  if (udp != nullptr) {
    const auto n = udp->counts();
    std::printf(
        "conav-station: stylus datagrams accepted %llu, malformed %llu, reordered %llu, "
        "stale %llu\n",
        static_cast<unsigned long long>(n.accepted), static_cast<unsigned long long>(n.malformed),
        static_cast<unsigned long long>(n.reordered), static_cast<unsigned long long>(n.stale));
  } else if (dds != nullptr) {
    std::printf("conav-station: stylus samples refused (non-finite) %llu\n",
                static_cast<unsigned long long>(dds->rejected()));
  }
  std::fflush(stdout);
}

}  // namespace conav::clients
