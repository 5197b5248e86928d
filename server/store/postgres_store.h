#pragma once

#include <memory>
#include <mutex>
#include <string>

#include "server/session/session_store.h"
#include "server/store/grid_rows.h"

namespace pqxx {
class transaction_base;
}

namespace conav::store {

/// Sessions in PostgreSQL (`store: postgresql://USER@HOST:PORT/DB`), shared by several
/// servers. One connection, made again after it breaks (the next call's, not a loop's); each
/// batch is one transaction. Migrations run under an advisory lock, so replicas started
/// together migrate once.
class PostgresStore final : public session::SessionStore {
 public:
  /// Connects (within connect_timeout, 5 s unless the URL says) and migrates.
  /// @throws session::StoreError naming the server and PostgreSQL's reason.
  explicit PostgresStore(const std::string& url);
  ~PostgresStore() override;

  std::string describe() const override { return shown_; }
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
  struct Connection;  ///< libpqxx's, kept out of this header.
  /// Runs `f(pqxx::connection&)` on the connection (made again when it broke), turning PostgreSQL's
  /// exceptions into StoreError (and dropping a broken connection, so the next call connects
  /// again).
  template <class F>
  auto guarded(const char* what, F&& f);
  /// The grids records name, read in transaction `t` (which must outlive the calls).
  session::GridSource grids(pqxx::transaction_base& t);

  std::string url_;
  std::string shown_;  ///< The URL without a password.
  std::mutex mutex_;
  std::unique_ptr<Connection> conn_;
  GridShelf shelf_;
};

/// `url` with any password replaced by "***", for logs.
std::string redact_url(const std::string& url);

}  // namespace conav::store
