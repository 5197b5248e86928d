#pragma once

#include <atomic>
#include <limits>

#include "server/session/clock.h"

namespace conav::session {

/// Until when this replica's lease on a session surely holds in the store, on the session
/// clock: the time the last good renewal (or the take) was sent, plus the lease. The lease
/// keeper moves it on with each renewal; the robot stream reads it, without a lock, before
/// every command it drives. So a replica whose renewal hangs (a cut link to the store), or
/// that wakes up from a stop, never drives past its lease, whatever the keeper's thread is
/// doing: the next replica may take the session from that moment on.
class LeaseDeadline {
 public:
  explicit LeaseDeadline(TimePoint until) : until_(until.time_since_epoch().count()) {}

  void extend_to(TimePoint until) {
    until_.store(until.time_since_epoch().count(), std::memory_order_release);
  }
  /// Given up or lost: it holds no longer.
  void lapse() { until_.store(std::numeric_limits<Rep>::min(), std::memory_order_release); }
  bool holds_at(TimePoint now) const {
    return now.time_since_epoch().count() < until_.load(std::memory_order_acquire);
  }

 private:
  using Rep = TimePoint::rep;
  std::atomic<Rep> until_;
};

}  // namespace conav::session
