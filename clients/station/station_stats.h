#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <optional>

#include "clients/common/client_logic.h"
#include "clients/common/percentiles.h"
#include "clients/common/pilot_link.h"
#include "clients/station/force_renderer.h"
#include "devices/api/haptic_device.h"

namespace conav::clients {

/// What the station measured, for its summary at exit. Thread-safe through `mutex`.
struct StationStats {
  std::mutex mutex;
  // Bounded however long the station runs.
  SampleReservoir chain_us;         ///< Stylus sample -> force on the device.
  SampleReservoir round_trip_us;    ///< Command sent -> its reply received.
  SampleReservoir setpoint_age_us;  ///< Age of the set-point rendered.
  std::uint64_t sent = 0, replies = 0, held_back = 0, late = 0;
  std::optional<Clock::time_point> first_sent, last_reply;
  // The latest, for the pilot's screen's status line.
  std::optional<double> setpoint_age_s;  ///< Of the set-point rendered last.
  bool fading = false;                   ///< The force is fading (a stale set-point).
  bool at_goal = false, planning = false, robot_lost = false;  ///< As the last reply said.

  /// The summary lines at exit (stylus -> force, rates, round trip, set-point age).
  void print();
};

/// run_force_loop() as the station runs it: it says once per episode when the force fades
/// and comes back, and keeps the chain's and the set-point age's statistics.
void render_with_stats(devices::HapticDevice& device, const PilotLink& link,
                       ForceRenderer& renderer, StationStats& stats, const std::atomic<bool>& stop);

}  // namespace conav::clients
