#include "server/session/lease_keeper.h"

#include <set>

#include "server/session/service_error.h"
#include "server/session/thread_priority.h"

namespace conav::session {
namespace {

std::chrono::steady_clock::duration seconds_of(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(s));
}

}  // namespace

LeaseKeeper::LeaseKeeper(SessionStore& store, std::string replica, double lease_s,
                         const Clock& clock, std::function<void(const std::string&, Loss)> on_lost)
    : store_(store),
      replica_(std::move(replica)),
      lease_s_(lease_s),
      // In whole ticks, so that three turns never outlast the lease (no rounding of doubles).
      period_(seconds_of(lease_s) / 3),
      ttl_(seconds_of(lease_s)),
      clock_(clock),
      on_lost_(std::move(on_lost)) {}

LeaseKeeper::~LeaseKeeper() { stop(); }

void LeaseKeeper::stop() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

LeaseKeeper::Claim LeaseKeeper::claim(const std::string& id,
                                      std::shared_ptr<const LeaseDeadline>* deadline) {
  const std::lock_guard lock(mutex_);
  if (const auto it = leases_.find(id); it != leases_.end() && it->second.streams > 0) {
    ++it->second.streams;  // Held and renewed by the turns.
    if (deadline) *deadline = it->second.deadline;
    return Claim::kAlreadyHeld;
  }
  const TimePoint sent = clock_.now();
  try {
    if (!store_.acquire_lease(id, replica_, lease_s_)) {
      ++stats_.refused;
      SessionStore::LeaseView holder;
      try {
        holder = store_.ask_for_lease(id, replica_);  // The holder hands it over (turn()).
      } catch (const StoreError&) {
        holder.left_s = lease_s_;  // At most that.
      }
      // The clients ask again when the lease runs out (if not renewed), not on a backoff
      // schedule that finds it free only later: a failover's gap is that time.
      throw ServiceError(ErrorCode::kUnavailable, "session '" + id + "' is served by replica '" +
                                                      holder.replica + "'; its lease lasts up to " +
                                                      std::to_string(lease_s_) +
                                                      " s unless renewed: try again")
          .retry_after(holder.left_s);
    }
  } catch (const StoreError& e) {
    throw ServiceError(ErrorCode::kUnavailable,
                       "the session store did not answer for the lease: " + std::string(e.what()));
  }
  Lease& lease = leases_[id];  // Perhaps one being released: taken again.
  if (!lease.deadline) {       // New here.
    lease.taken = sent;
    ++stats_.taken;
  }
  lease.streams = 1;
  lease.renewed = sent;
  if (lease.deadline) {
    lease.deadline->extend_to(sent + ttl_);
  } else {
    lease.deadline = std::make_shared<LeaseDeadline>(sent + ttl_);
  }
  if (deadline) *deadline = lease.deadline;
  return Claim::kTaken;
}

void LeaseKeeper::abandon(const std::string& id) {
  const std::lock_guard lock(mutex_);
  if (const auto it = leases_.find(id); it != leases_.end()) {
    it->second.deadline->lapse();
    leases_.erase(it);
  }
  try {
    store_.release_lease(id, replica_);
  } catch (const StoreError&) {
    // It runs out on its own within lease_s.
  }
}

void LeaseKeeper::release(const std::string& id) {
  const std::lock_guard lock(mutex_);
  const auto it = leases_.find(id);
  if (it == leases_.end() || it->second.streams == 0) return;
  if (--it->second.streams == 0) it->second.released = clock_.now();
}

bool LeaseKeeper::holds(const std::string& id) const {
  const std::lock_guard lock(mutex_);
  return leases_.contains(id);
}

void LeaseKeeper::turn(TimePoint now) {
  std::vector<std::pair<std::string, Loss>> lost;
  {
    const std::lock_guard lock(mutex_);
    ++turns_;
    std::vector<std::string> serving;
    for (auto it = leases_.begin(); it != leases_.end();) {
      if (it->second.streams > 0) {
        serving.push_back(it->first);
        ++it;
        continue;
      }
      if (now - it->second.released < period_) {  // Kept a turn for a quick reconnect.
        ++it;
        continue;
      }
      try {
        store_.release_lease(it->first, replica_);
      } catch (const StoreError&) {
        // It runs out on its own within lease_s.
      }
      it->second.deadline->lapse();
      it = leases_.erase(it);
    }
    // Every lease this replica serves, in one statement: a turn costs one round trip to the
    // store however many sessions it serves.
    try {
      const SessionStore::Renewal renewal = store_.renew_leases(serving, replica_, lease_s_);
      const std::set<std::string> ok(renewal.renewed.begin(), renewal.renewed.end());
      const std::set<std::string> wanted(renewal.wanted.begin(), renewal.wanted.end());
      for (const std::string& id : serving) {
        if (!ok.contains(id)) {
          lost.emplace_back(id, Loss::kLost);  // Run out here and taken by another replica, or
          continue;                            // deleted.
        }
        Lease& lease = leases_[id];
        lease.renewed = now;
        lease.deadline->extend_to(now + ttl_);
        if (wanted.contains(id) && now - lease.taken >= ttl_) {
          lost.emplace_back(id, Loss::kHandedOver);
        }
      }
    } catch (const StoreError&) {
      // The store is away: drive on only while the last renewal surely holds, and never
      // wait for a turn that would come after it ran out. Judged by the clock now, not at the
      // turn's start: a call that hung (a cut link) before it failed took that time too.
      const TimePoint failed = clock_.now();
      for (const std::string& id : serving) {
        if (failed + period_ >= leases_[id].renewed + ttl_) lost.emplace_back(id, Loss::kLost);
      }
    }
    for (const auto& [id, why] : lost) {
      ++(why == Loss::kHandedOver ? stats_.handed_over : stats_.lost);
      leases_[id].deadline->lapse();  // No more driving here, before the store lets it go.
      leases_.erase(id);
      if (why != Loss::kHandedOver) continue;
      try {
        store_.release_lease(id, replica_);  // The one that asked takes it at once.
      } catch (const StoreError&) {
        // It runs out on its own within lease_s.
      }
    }
  }
  for (const auto& [id, why] : lost) on_lost_(id, why);
}

void LeaseKeeper::start() {
  thread_ = std::thread([this] {
    name_this_thread("conav-leases");  // At the streams' priority: a late renewal loses them.
    std::unique_lock lock(mutex_);
    while (!stop_) {
      wake_.wait_for(lock, period_, [&] { return stop_; });
      if (stop_) break;
      lock.unlock();
      turn(clock_.now());
      lock.lock();
    }
  });
}

LeaseKeeper::Stats LeaseKeeper::stats() const {
  const std::lock_guard lock(mutex_);
  Stats out = stats_;
  out.held = leases_.size();
  return out;
}

std::uint64_t LeaseKeeper::turns() const {
  const std::lock_guard lock(mutex_);
  return turns_;
}

}  // namespace conav::session
