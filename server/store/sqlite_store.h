#pragma once

#include <memory>
#include <mutex>
#include <string>

#include "server/session/session_store.h"
#include "server/store/grid_rows.h"

struct sqlite3;

namespace conav::store {

/// Sessions in one SQLite file (`store: sqlite:///PATH`), in WAL mode: a single server
/// survives restarts with no other process. Writes are one transaction per batch with
/// synchronous=NORMAL (durable across a crash of the process; a power cut may lose the last
/// batches, never corrupt the file).
class SqliteStore final : public session::SessionStore {
 public:
  /// Opens (creating the file if needed) and migrates.
  /// @throws session::StoreError naming the path and SQLite's reason.
  explicit SqliteStore(const std::string& path);
  ~SqliteStore() override;

  std::string describe() const override { return "sqlite://" + path_; }
  void apply(const session::StoreBatch& batch) override;
  std::vector<session::SessionRecord> load_sessions(std::vector<std::string>* unreadable) override;
  std::optional<session::SessionRecord> load_session(const std::string& id) override;
  std::vector<session::MapRecord> load_maps() override;
  int schema_version() override;
  bool shared() const override;
  bool acquire_lease(const std::string& session_id, const std::string& replica,
                     double ttl_s) override;
  Renewal renew_leases(const std::vector<std::string>& session_ids, const std::string& replica,
                       double ttl_s) override;
  void release_lease(const std::string& session_id, const std::string& replica) override;
  LeaseView lease_of(const std::string& session_id) override;
  LeaseView ask_for_lease(const std::string& session_id, const std::string& replica) override;

 private:
  void exec(const std::string& sql);  // Requires mutex_.
  int version_locked();               // Requires mutex_.
  /// The grids records name, read from this file. Call with mutex_ held; so is it called.
  session::GridSource grids_locked();

  const std::string path_;
  std::mutex mutex_;
  sqlite3* db_ = nullptr;
  GridShelf shelf_;
};

}  // namespace conav::store
