#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "server/session/clock.h"
#include "server/session/lease_deadline.h"
#include "server/session/session_store.h"

namespace conav::session {

/// This replica's leases on the sessions of a shared store (PostgreSQL), so that one replica
/// at a time serves a session's drive streams. A lease is taken when a session's first drive
/// stream attaches here, renewed with every other one in one statement each turn (a third of
/// lease_s apart), and given up a turn after the last stream went (a robot that reconnects at
/// once finds it still here).
///
/// The safety rule: a replica whose renewals fail gives a session up at the last turn before
/// its last good renewal could run out: when the next turn would come at or after
/// renewed + lease_s, with `renewed` the time the renewal was sent (so the store, which
/// stamps it later, lets it run at least that long). Two replicas never drive one session.
/// A turn can be late (a renewal that hangs, a stopped process): each lease's LeaseDeadline,
/// renewed + lease_s, stops the driving at that moment on its own.
///
/// A lease another replica asked for (a stream of the session reached it and was refused:
/// the router sends the session there now, e.g. nginx's ring once a restarted replica is
/// back) is handed over at the next turn, once it has been held here a lease_s: its streams
/// end, their clients reconnect through the router and find the other replica. Without it a
/// session whose pilot stream reached one replica and robot stream another (each routed while
/// the other replica was marked down) stays split: one holds the lease, the other is refused,
/// for as long as the first stream lasts. The lease_s held first keeps a router that changes
/// its mind from handing a session back and forth more than once a lease.
///
/// Time is the Clock's. The turns run on a thread of their own (start()), or are called by
/// tests with a ManualClock (turn()). Thread-safe.
class LeaseKeeper {
 public:
  enum class Loss {
    kLost,        ///< Not renewed in time, or taken by another replica after it ran out.
    kHandedOver,  ///< Given to another replica that asked for it.
  };
  /// `on_lost(id, why)` is told of each session given up either way (another replica may take
  /// it); called from turn() with no lock of the keeper's held. The store must outlive the
  /// keeper.
  LeaseKeeper(SessionStore& store, std::string replica, double lease_s, const Clock& clock,
              std::function<void(const std::string&, Loss)> on_lost);
  /// Stops the thread (stop()).
  ~LeaseKeeper();
  LeaseKeeper(const LeaseKeeper&) = delete;
  LeaseKeeper& operator=(const LeaseKeeper&) = delete;

  enum class Claim {
    kAlreadyHeld,  ///< Another drive stream of a session leased here: counted.
    kTaken,        ///< The lease was taken now.
  };
  /// A drive stream of `id` attaches. `deadline`, when given, gets the lease's deadline (the
  /// same object for as long as the lease is held here; lapsed once it is given up or lost).
  /// @throws ServiceError(kUnavailable) while another replica's lease runs (naming it), or
  ///   when the store does not answer.
  Claim claim(const std::string& id, std::shared_ptr<const LeaseDeadline>* deadline = nullptr);
  /// Gives up a lease claim() just took, when the caller cannot use the session after all.
  void abandon(const std::string& id);
  /// A drive stream of `id` ended: the lease is given up a turn after the last one.
  void release(const std::string& id);
  /// Whether a lease on `id` is held here (served or being released).
  bool holds(const std::string& id) const;

  /// One turn at `now`: renews what is served, gives up what was released a turn ago, and
  /// gives up (on_lost) what can no longer be renewed in time or another replica asked for.
  void turn(TimePoint now);
  /// Turns every lease_s / 3 on a thread of its own until stop() or the keeper is destroyed.
  void start();
  /// Ends the turns' thread (the leases stay known, for holds()); idempotent.
  void stop();
  /// Turns taken so far (for tests that wait for one).
  std::uint64_t turns() const;

  /// What the leases did, for the metrics (conav_leases): how many are held now, and the
  /// totals since start.
  struct Stats {
    std::size_t held = 0;
    std::uint64_t taken = 0;        ///< Taken here (a session's first stream here).
    std::uint64_t refused = 0;      ///< Claims refused: another replica held the lease.
    std::uint64_t handed_over = 0;  ///< Given to a replica that asked for them.
    std::uint64_t lost = 0;         ///< Not renewed in time, or taken after they ran out.
  };
  Stats stats() const;
  /// How often the turns come.
  std::chrono::steady_clock::duration period() const { return period_; }

 private:
  struct Lease {
    std::size_t streams = 0;
    TimePoint taken{};     ///< When the lease was taken here.
    TimePoint renewed{};   ///< When the last renewal that succeeded (or the take) was sent.
    TimePoint released{};  ///< When the last stream ended.
    std::shared_ptr<LeaseDeadline> deadline;  ///< renewed + lease_s.
  };

  SessionStore& store_;
  const std::string replica_;
  const double lease_s_;
  const std::chrono::steady_clock::duration period_, ttl_;
  const Clock& clock_;
  const std::function<void(const std::string&, Loss)> on_lost_;
  mutable std::mutex mutex_;
  std::map<std::string, Lease> leases_;
  std::uint64_t turns_ = 0;
  Stats stats_;  ///< Its totals (held is counted when asked).
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace conav::session
