#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "server/session/session_record.h"

namespace conav::session {

/// A store that could not do what it was asked (unreachable, refused, malformed contents).
class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What one write changes, applied all or nothing.
struct StoreBatch {
  std::vector<SessionRecord> sessions;  ///< Inserted, or replacing the record of that id.
  std::vector<std::string> removed_sessions;
  std::vector<MapRecord> maps;
  std::vector<std::string> removed_maps;
  bool empty() const {
    return sessions.empty() && removed_sessions.empty() && maps.empty() && removed_maps.empty();
  }
};

/// Where sessions outlive the process: the one seam between the session layer and a
/// database (server/store holds the SQLite and PostgreSQL back ends). The server calls it from
/// its store writer's thread and at start, never from a stream's thread. Implementations are
/// thread-safe, and apply their schema migrations when opened.
class SessionStore {
 public:
  virtual ~SessionStore() = default;

  /// For logs: the back end and where it is, without credentials.
  virtual std::string describe() const = 0;
  /// @throws StoreError; nothing of the batch is applied then.
  virtual void apply(const StoreBatch& batch) = 0;
  /// Every session record, in id order. A record the store holds but cannot read is skipped
  /// and named in `unreadable` (it is not deleted: a newer server may read it).
  /// @throws StoreError.
  virtual std::vector<SessionRecord> load_sessions(std::vector<std::string>* unreadable) = 0;
  /// @throws StoreError.
  virtual std::optional<SessionRecord> load_session(const std::string& id) = 0;
  /// Every uploaded map, in id order. @throws StoreError.
  virtual std::vector<MapRecord> load_maps() = 0;
  /// The schema version the store is at (after its migrations).
  virtual int schema_version() = 0;
};

}  // namespace conav::session
