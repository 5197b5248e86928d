#pragma once

#include <cstddef>
#include <string>

#include <CLI/CLI.hpp>

#include "clients/common/client_logic.h"
#include "clients/common/command_line.h"
#include "clients/common/connection.h"
#include "clients/station/station_device.h"

namespace conav::clients {

/// conav-station's command line.
struct StationOptions {
  ConnectionOptions connection;
  std::string session, token;
  DeviceChoice device;
  int rate_hz = 100, device_hz = 1000, max_setpoint_age_ms = 500, ramp_ms = 200;
  std::size_t max_in_flight = 256;
  bool exit_at_goal = false;
  bool predict = true;
  StylusMapping mapping;
  /// The simulated pilot disagrees (steers sideways, ignoring the force) from this long after
  /// start, for disagree_for_s; 0: never.
  double disagree_at_s = 0.0, disagree_for_s = 2.0, disagree_lateral_m = 0.04;
  /// The pilot's screen (clients/screen): HOST:PORT to serve it at; empty: none.
  std::string screen_listen;
  bool screen_insecure = false, screen_show_path = false;
};

/// Adds conav-station's flags (the connection's included) to `app`, bound to `o`.
void add_station_flags(CLI::App& app, StationOptions& o);

}  // namespace conav::clients
