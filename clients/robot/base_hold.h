#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <optional>

#include "clients/common/client_logic.h"
#include "devices/api/robot_base.h"

namespace conav::clients {

/// What the base is told, each base period: the last drive command while it is younger than
/// the deadman's timeout and the odometry is fresh; zero twist otherwise. The robot stops by
/// itself when what it acts on goes stale, whatever the server does: a silent server (the
/// deadman), a base whose odometry stopped or is refused (what the server's commands were
/// computed from is no longer true). Time is handed in. Thread-safe.
class BaseHold {
 public:
  BaseHold(std::chrono::milliseconds deadman, std::chrono::milliseconds odometry_timeout)
      : deadman_(deadman), odometry_timeout_(odometry_timeout) {}

  /// A drive command from the server (a rejected one drives as zero).
  void on_command(double speed_mps, double yaw_rate_radps, Clock::time_point now);

  struct Twist {
    double speed_mps = 0.0;
    double yaw_rate_radps = 0.0;
    const char* why = "deadman";  ///< "server", "deadman" or "odometry stale".
  };
  /// The twist for now, given when the newest accepted odometry sample came (nothing: none
  /// yet, or a simulated base that always knows its pose: pass `now`).
  Twist twist(Clock::time_point now, std::optional<Clock::time_point> odometry_stamp) const;
  /// Whether odometry stamped `stamp` is fresh enough to forward and to drive on at `now`.
  bool fresh(Clock::time_point now, std::optional<Clock::time_point> stamp) const {
    return stamp && now - *stamp <= odometry_timeout_;
  }

 private:
  mutable std::mutex mutex_;
  Deadman deadman_;
  const std::chrono::milliseconds odometry_timeout_;
};

/// The base's own loop, every `period` until `stop`: commands `hold`'s twist, prints a line
/// each time it changes between moving and stopped, or its reason ("conav-robot: t=T twist V
/// W (WHY)", T on the steady clock), calls `tick` (a simulated base's step, a report), and
/// leaves the base at zero. `odometry_stamp` gives the newest odometry's time.
void run_base_loop(devices::RobotBase& base, const BaseHold& hold, std::chrono::milliseconds period,
                   const std::function<std::optional<Clock::time_point>()>& odometry_stamp,
                   const std::function<void()>& tick, const std::atomic<bool>& stop);

}  // namespace conav::clients
