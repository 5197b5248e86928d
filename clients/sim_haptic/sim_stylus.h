#pragma once

#include <atomic>
#include <string>

namespace conav::clients {

/// The simulated stylus (its virtual pilot's hand) at `rate_hz` until `stop`, as a ROS 2
/// Geomagic driver would publish it: PoseStamped on /phantom/pose, the WrenchStamped from
/// /phantom/force_feedback rendered while it is fresh (200 ms). Returns the exit code.
int run_dds_stylus(int rate_hz, const std::atomic<bool>& stop);

/// The same on the UDP link: stylus datagrams from `local` to the station, its force
/// datagrams rendered while fresh. Returns the exit code (2 when the link cannot be opened).
int run_udp_stylus(int rate_hz, const std::string& local, const std::string& station,
                   const std::atomic<bool>& stop);

}  // namespace conav::clients
