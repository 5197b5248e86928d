#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <mutex>

#include "server/session/clock.h"
#include "server/session/session_store.h"

namespace conav::session {

/// A SessionStore in memory, for the session layer's tests: it keeps records as the
/// SQL back ends do (their JSON text), counts batches and can be made to fail.
class MemoryStore final : public SessionStore {
 public:
  std::string describe() const override { return "memory"; }
  void apply(const StoreBatch& b) override {
    const std::lock_guard lock(mutex_);
    if (fail_) throw StoreError("memory: made to fail");
    for (const SessionRecord& r : b.sessions) sessions_[r.id] = to_json(r);
    for (const std::string& id : b.removed_sessions) sessions_.erase(id);
    for (const MapRecord& m : b.maps) maps_[m.id] = to_json(m);
    for (const std::string& id : b.removed_maps) maps_.erase(id);
    ++batches_;
  }
  std::vector<SessionRecord> load_sessions(std::vector<std::string>* unreadable) override {
    const std::lock_guard lock(mutex_);
    std::vector<SessionRecord> out;
    for (const auto& [id, text] : sessions_) {
      try {
        out.push_back(session_record_from_json(text));
      } catch (const std::invalid_argument&) {
        if (unreadable) unreadable->push_back(id);
      }
    }
    return out;
  }
  std::optional<SessionRecord> load_session(const std::string& id) override {
    const std::lock_guard lock(mutex_);
    const auto it = sessions_.find(id);
    if (it == sessions_.end()) return std::nullopt;
    return session_record_from_json(it->second);
  }
  std::vector<MapRecord> load_maps() override {
    const std::lock_guard lock(mutex_);
    std::vector<MapRecord> out;
    for (const auto& [id, text] : maps_) out.push_back(map_record_from_json(text));
    return out;
  }
  int schema_version() override { return 1; }
  bool shared() const override { return shared_; }
  bool acquire_lease(const std::string& id, const std::string& replica, double ttl_s) override {
    const std::lock_guard lock(mutex_);
    if (fail_) throw StoreError("memory: made to fail");
    const double now = now_s();
    auto it = leases_.find(id);
    if (it != leases_.end() && it->second.replica != replica && it->second.expires >= now) {
      return false;
    }
    Lease& l = leases_[id];
    if (l.replica != replica) l.wanted = kNever;  // Asked of the one before.
    l.replica = replica;
    l.expires = now + ttl_s;
    return true;
  }
  Renewal renew_leases(const std::vector<std::string>& ids, const std::string& replica,
                       double ttl_s) override {
    std::function<void()> hook;  // Called with no lock held: it may block, as a hung call.
    {
      const std::lock_guard lock(mutex_);
      hook = before_renew_;
    }
    if (hook) hook();
    const std::lock_guard lock(mutex_);
    if (fail_) throw StoreError("memory: made to fail");
    Renewal out;
    const double now = now_s();
    for (const std::string& id : ids) {
      auto it = leases_.find(id);
      if (it == leases_.end() || it->second.replica != replica) continue;
      it->second.expires = now + ttl_s;
      out.renewed.push_back(id);
      if (it->second.wanted >= now - 2 * ttl_s) out.wanted.push_back(id);
    }
    return out;
  }
  void release_lease(const std::string& id, const std::string& replica) override {
    const std::lock_guard lock(mutex_);
    if (auto it = leases_.find(id); it != leases_.end() && it->second.replica == replica) {
      leases_.erase(it);
    }
  }
  LeaseView lease_of(const std::string& id) override {
    const std::lock_guard lock(mutex_);
    auto it = leases_.find(id);
    if (it == leases_.end() || it->second.expires < now_s()) return {};
    return {it->second.replica, it->second.expires - now_s()};
  }
  LeaseView ask_for_lease(const std::string& id, const std::string& replica) override {
    const std::lock_guard lock(mutex_);
    if (fail_) throw StoreError("memory: made to fail");
    auto it = leases_.find(id);
    if (it == leases_.end() || it->second.replica == replica || it->second.expires < now_s()) {
      return {};
    }
    it->second.wanted = now_s();
    return {it->second.replica, it->second.expires - now_s()};
  }
  void set_shared(bool shared) { shared_ = shared; }

  /// Runs at the start of each renew_leases (a test's way to make the call take time).
  /// Thread-safe: the keeper's own thread may be renewing meanwhile.
  void before_renew(std::function<void()> f) {
    const std::lock_guard lock(mutex_);
    before_renew_ = std::move(f);
  }

  void set_failing(bool fail) {
    const std::lock_guard lock(mutex_);
    fail_ = fail;
  }
  std::size_t batches() const {
    const std::lock_guard lock(mutex_);
    return batches_;
  }
  std::size_t session_count() const {
    const std::lock_guard lock(mutex_);
    return sessions_.size();
  }
  /// The store's own clock, which its leases run on (the steady clock unless told).
  void use_clock(const Clock* clock) {
    const std::lock_guard lock(mutex_);
    clock_ = clock;
  }
  /// Puts raw text where a session record goes (a corrupt row).
  void put_raw(const std::string& id, const std::string& text) {
    const std::lock_guard lock(mutex_);
    sessions_[id] = text;
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::string, std::string> sessions_, maps_;
  std::size_t batches_ = 0;
  bool fail_ = false;
  std::function<void()> before_renew_;
  bool shared_ = false;
  static constexpr double kNever = -1e300;
  struct Lease {
    std::string replica;
    double expires = 0.0;
    double wanted = kNever;  ///< When another replica last asked for it.
  };
  std::map<std::string, Lease> leases_;
  const Clock* clock_ = nullptr;
  double now_s() const {
    const TimePoint now = clock_ ? clock_->now() : std::chrono::steady_clock::now();
    return std::chrono::duration<double>(now.time_since_epoch()).count();
  }
};

}  // namespace conav::session
