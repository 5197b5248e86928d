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
  /// @throws StoreError; nothing of the batch is applied then. A shared store fences the
  /// records by their leases: one whose written_by is not the replica of the session's lease
  /// row (held, or run out and not yet taken over) is dropped, the rest applied.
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

  /// Several servers share this store (PostgreSQL): sessions are served under leases, loaded
  /// when asked for, and written only by the replica that serves them. False for a store one
  /// server owns (SQLite).
  virtual bool shared() const = 0;
  /// Takes the lease on a session's streams for `replica`, or renews its own, until `ttl_s`
  /// from now on the store's clock: true when `replica` holds it now; false when another
  /// replica's lease has not expired (nor been released). Atomic between replicas.
  /// @throws StoreError.
  virtual bool acquire_lease(const std::string& session_id, const std::string& replica,
                             double ttl_s) = 0;
  /// What renew_leases did.
  struct Renewal {
    /// The ids renewed. Those missing are no longer the replica's (taken by another replica
    /// after they expired, or their session was deleted).
    std::vector<std::string> renewed;
    /// Those of `renewed` another replica asked for (ask_for_lease) within the last
    /// 2 x ttl_s: a stream of the session reached it, so the router sends the session there.
    std::vector<std::string> wanted;
  };
  /// Renews, in one statement, the leases `replica` holds on `session_ids`, until `ttl_s` from
  /// now. @throws StoreError.
  virtual Renewal renew_leases(const std::vector<std::string>& session_ids,
                               const std::string& replica, double ttl_s) = 0;
  /// Gives the lease up, if `replica` holds it. @throws StoreError.
  virtual void release_lease(const std::string& session_id, const std::string& replica) = 0;
  /// A session's lease as the store sees it now.
  struct LeaseView {
    std::string replica;  ///< Empty: nobody holds it, or it has expired.
    double left_s = 0.0;  ///< How long it lasts unless renewed, on the store's clock.
  };
  /// @throws StoreError.
  virtual LeaseView lease_of(const std::string& session_id) = 0;
  /// `replica` was refused the lease (acquire_lease) for a stream that reached it: tells the
  /// holder, whose renewals report the session wanted until the lease changes hands, and
  /// returns the lease as lease_of does. Nothing is asked of a lease that has expired.
  /// @throws StoreError.
  virtual LeaseView ask_for_lease(const std::string& session_id, const std::string& replica) = 0;
  /// Who holds the lease now (empty: nobody, or expired). @throws StoreError.
  std::string lease_holder(const std::string& session_id) { return lease_of(session_id).replica; }
};

}  // namespace conav::session
