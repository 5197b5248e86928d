#include "server/session/store_writer.h"

#include <algorithm>

namespace conav::session {
namespace {

using SteadyTime = std::chrono::steady_clock::time_point;

double unix_now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

constexpr std::chrono::milliseconds kMaxRetryWait{5000};

}  // namespace

StoreWriter::StoreWriter(SessionStore& store, const Clock& clock, Source sessions, Reporter report,
                         std::chrono::milliseconds period, std::string replica,
                         ThreadPriority priority)
    : store_(store),
      clock_(clock),
      sessions_(std::move(sessions)),
      report_(std::move(report)),
      period_(period),
      replica_(std::move(replica)),
      thread_([this, priority] {
        name_this_thread("conav-store");
        if (const std::string problem = set_this_thread_priority(priority); !problem.empty()) {
          report_("its thread keeps its priority: " + problem, true);
        }
        run();
      }) {}

StoreWriter::~StoreWriter() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  thread_.join();
  flush();  // What changed in the last period (a clean shutdown loses nothing).
}

void StoreWriter::removed(const std::string& session_id) {
  const std::lock_guard lock(mutex_);
  removed_.push_back(session_id);
  if (!unwritten_since_) unwritten_since_ = clock_.now();
}

void StoreWriter::map_stored(MapRecord map) {
  const std::lock_guard lock(mutex_);
  std::string id = map.id;
  maps_[id] = std::move(map);
  if (!unwritten_since_) unwritten_since_ = clock_.now();
}

void StoreWriter::map_removed(const std::string& map_id) {
  const std::lock_guard lock(mutex_);
  maps_[map_id] = std::nullopt;
  if (!unwritten_since_) unwritten_since_ = clock_.now();
}

bool StoreWriter::flush() {
  const std::lock_guard lock(write_mutex_);
  return write_pending();
}

StoreWriter::Stats StoreWriter::stats() const {
  const std::lock_guard lock(mutex_);
  Stats s = stats_;
  s.lag_s = unwritten_since_
                ? std::chrono::duration<double>(clock_.now() - *unwritten_since_).count()
                : 0.0;
  return s;
}

void StoreWriter::run() {
  std::chrono::milliseconds wait = period_;
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    wake_.wait_for(lock, wait, [&] { return stopping_; });
    if (stopping_) break;
    lock.unlock();
    bool ok = false;
    {
      const std::lock_guard write(write_mutex_);
      ok = write_pending();
    }
    // A store that refuses is asked again later and later, up to 5 s, not every period.
    wait = ok ? period_ : std::min(kMaxRetryWait, std::max(period_, wait * 2));
    lock.lock();
  }
}

bool StoreWriter::write_pending() {
  const double now_unix = unix_now_s();
  {
    const std::lock_guard lock(mutex_);
    for (std::string& id : removed_) pending_removed_.push_back(std::move(id));
    removed_.clear();
    for (auto& [id, map] : maps_) pending_maps_[id] = std::move(map);
    maps_.clear();
  }
  const auto is_removed = [&](const std::string& id) {
    return std::find(pending_removed_.begin(), pending_removed_.end(), id) !=
           pending_removed_.end();
  };
  bool found_change = false;
  for (const std::shared_ptr<Session>& s : sessions_()) {
    if (s->closed() || is_removed(s->id())) continue;  // Closed sessions are removed, not kept.
    const std::uint64_t v = s->version();
    const auto w = written_.find(s->id());
    if (w != written_.end() && w->second == v) continue;
    const auto p = pending_.find(s->id());
    if (p != pending_.end() && p->second.second == v) continue;
    SessionRecord r = s->record(now_unix);
    r.written_by = replica_;
    pending_.insert_or_assign(s->id(), std::pair{std::move(r), v});
    found_change = true;
  }
  for (const std::string& id : pending_removed_) pending_.erase(id);
  if (pending_.empty() && pending_removed_.empty() && pending_maps_.empty()) {
    const std::lock_guard lock(mutex_);
    unwritten_since_.reset();
    return true;
  }
  if (found_change) {
    const std::lock_guard lock(mutex_);
    if (!unwritten_since_) unwritten_since_ = clock_.now();
  }

  StoreBatch batch;
  for (const auto& [id, entry] : pending_) batch.sessions.push_back(entry.first);
  batch.removed_sessions = pending_removed_;
  for (const auto& [id, map] : pending_maps_) {
    if (map) {
      batch.maps.push_back(*map);
    } else {
      batch.removed_maps.push_back(id);
    }
  }
  const SteadyTime started = std::chrono::steady_clock::now();
  std::string error;
  try {
    store_.apply(batch);
  } catch (const std::exception& e) {
    error = e.what();
  }
  const double took_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  bool was_failing = false;
  {
    const std::lock_guard lock(mutex_);
    was_failing = stats_.failing;
    if (!error.empty()) {
      ++stats_.failures;
      stats_.failing = true;
    } else {
      ++stats_.batches;
      stats_.records += batch.sessions.size();
      stats_.last_batch_s = took_s;
      stats_.total_batch_s += took_s;
      stats_.max_batch_s = std::max(stats_.max_batch_s, took_s);
      stats_.failing = false;
      // Anything queued meanwhile waits for the next batch, from now.
      unwritten_since_.reset();
      if (!removed_.empty() || !maps_.empty()) unwritten_since_ = clock_.now();
    }
  }
  if (!error.empty()) {
    if (!was_failing && report_) {
      report_(store_.describe() + ": write failed, " + std::to_string(batch.sessions.size()) +
                  " session record(s) kept to try again: " + error,
              true);
    }
    return false;
  }
  for (const auto& [id, entry] : pending_) written_[id] = entry.second;
  for (const std::string& id : pending_removed_) written_.erase(id);
  pending_.clear();
  pending_removed_.clear();
  pending_maps_.clear();
  if (was_failing && report_) report_(store_.describe() + ": writing again", false);
  return true;
}

}  // namespace conav::session
