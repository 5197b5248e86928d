#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "devices/api/haptic_device.h"
#include "devices/dds/dds_haptic_device.h"
#include "devices/sim/sim_haptic_device.h"
#include "devices/udp/udp_haptic_link.h"

namespace conav::clients {

/// The station's haptic device, chosen by --device: everything else sees a HapticDevice.
struct StationDevice {
  std::unique_ptr<devices::HapticDevice> device;
  devices::SimHapticDevice* sim = nullptr;  ///< Set for --device sim (it needs stepping).
  devices::udp::UdpHapticDevice* udp = nullptr;
  devices::dds::DdsHapticDevice* dds = nullptr;

  /// Samples the device link refused so far (malformed, reordered, stale, non-finite).
  std::uint64_t refused() const;
  /// Prints the link's accept/refuse counts (nothing for the in-process simulator).
  void report_refused() const;
};

struct DeviceChoice {
  std::string kind = "sim";  ///< sim, udp or dds.
  std::string udp_listen = "127.0.0.1:47000";
  std::string pose_topic = "/phantom/pose";
  std::string force_topic = "/phantom/force_feedback";
};

/// @throws std::runtime_error when the device's link cannot be opened.
StationDevice open_device(const DeviceChoice& choice);

}  // namespace conav::clients
