#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "server/session/clock.h"
#include "server/session/session.h"
#include "server/session/session_store.h"
#include "server/session/thread_priority.h"

namespace conav::session {

/// Writes sessions through to a store from a thread of its own, so a store that is slow or
/// down never delays a guidance reply: every `period` it takes the record of each session
/// whose version() moved (a stream thread only bumps a counter) and writes them, with the
/// removals and maps queued since, in one batch. A failed batch is kept and tried again
/// (newer records replace older ones of the same session), with a wait that doubles up to
/// 5 s. Thread-safe.
class StoreWriter {
 public:
  /// The sessions to look at (the manager's, all of them), called from the writer's thread.
  using Source = std::function<std::vector<std::shared_ptr<Session>>()>;
  /// Told, from the writer's thread, when the store starts failing (error true) and when it
  /// works again: one line each, not one per batch.
  using Reporter = std::function<void(const std::string& line, bool error)>;

  /// `replica` signs every record it writes (SessionRecord::written_by). `clock` dates the
  /// changes waiting (Stats::lag_s); the thread's period and its retry waits are real time.
  StoreWriter(SessionStore& store, const Clock& clock, Source sessions, Reporter report,
              std::chrono::milliseconds period = std::chrono::milliseconds(100),
              std::string replica = "", ThreadPriority priority = ThreadPriority::kNormal);
  /// Stops the thread after one last flush.
  ~StoreWriter();
  StoreWriter(const StoreWriter&) = delete;
  StoreWriter& operator=(const StoreWriter&) = delete;

  /// Queues the removal of a closed or expired session (it is also written no more).
  void removed(const std::string& session_id);
  void map_stored(MapRecord map);
  void map_removed(const std::string& map_id);
  /// Writes everything changed now, on the calling thread; false when the store failed.
  bool flush();

  struct Stats {
    std::uint64_t batches = 0;   ///< Written.
    std::uint64_t records = 0;   ///< Session records written.
    std::uint64_t failures = 0;  ///< Batches the store refused.
    double last_batch_s = 0.0;   ///< How long the last written batch took.
    double total_batch_s = 0.0;  ///< All written batches' time (mean: / batches).
    double max_batch_s = 0.0;    ///< The longest written batch.
    double lag_s = 0.0;          ///< Age of the oldest change not yet written; 0: none.
    bool failing = false;        ///< The last attempt failed.
  };
  Stats stats() const;

 private:
  void run();
  bool write_pending();  // Requires write_mutex_.

  SessionStore& store_;
  const Clock& clock_;
  const Source sessions_;
  const Reporter report_;
  const std::chrono::milliseconds period_;
  const std::string replica_;

  std::mutex write_mutex_;  ///< One batch at a time (the thread's or a flush()'s); guards:
  std::map<std::string, std::uint64_t> written_;  ///< Version last written, by session id.
  std::map<std::string, std::pair<SessionRecord, std::uint64_t>> pending_;  ///< Not yet written.
  std::vector<std::string> pending_removed_;
  std::map<std::string, std::optional<MapRecord>> pending_maps_;

  mutable std::mutex mutex_;  ///< Guards what other threads queue, and stats_.
  std::condition_variable wake_;
  std::vector<std::string> removed_;
  std::map<std::string, std::optional<MapRecord>> maps_;  ///< nullopt: removed.
  Stats stats_;
  /// Since when something has been waiting to be written (queued or pending).
  std::optional<TimePoint> unwritten_since_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace conav::session
