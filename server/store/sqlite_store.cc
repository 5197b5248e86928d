#include "server/store/sqlite_store.h"

#include <sqlite3.h>

#include "server/store/grid_rows.h"
#include "server/store/migrations.h"

namespace conav::store {
namespace {

using session::StoreError;

/// A prepared statement, finalized on every path out.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK) {
      throw StoreError(std::string("sqlite: ") + sqlite3_errmsg(db) + " in: " + sql);
    }
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int i, const std::string& text) {
    check(
        sqlite3_bind_text(stmt_, i, text.data(), static_cast<int>(text.size()), SQLITE_TRANSIENT));
    return *this;
  }
  /// An empty `text` as NULL.
  Statement& bind_text_or_null(int i, const std::string& text) {
    if (!text.empty()) return bind(i, text);
    check(sqlite3_bind_null(stmt_, i));
    return *this;
  }
  Statement& bind(int i, double v) {
    check(sqlite3_bind_double(stmt_, i, v));
    return *this;
  }
  /// Steps once: true while there is a row.
  bool step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw StoreError(std::string("sqlite: ") + sqlite3_errmsg(db_));
  }
  /// Runs it (again), to the end.
  void run() {
    while (step()) {
    }
    reset();
  }
  /// Ready to bind and run again.
  void reset() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }
  std::string text(int col) const {
    const auto* p = sqlite3_column_text(stmt_, col);
    return p ? std::string(reinterpret_cast<const char*>(p),
                           static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col)))
             : std::string();
  }
  int integer(int col) const { return sqlite3_column_int(stmt_, col); }
  double real(int col) const { return sqlite3_column_double(stmt_, col); }

 private:
  void check(int rc) const {
    if (rc != SQLITE_OK) throw StoreError(std::string("sqlite: ") + sqlite3_errmsg(db_));
  }
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

}  // namespace

SqliteStore::SqliteStore(const std::string& path) : path_(path) {
  const int rc =
      sqlite3_open_v2(path.c_str(), &db_,
                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX, nullptr);
  if (rc != SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close(db_);
    db_ = nullptr;
    throw StoreError("cannot open the SQLite store " + path + ": " + why);
  }
  try {
    // Another process (an operator's sqlite3 shell) may hold it a moment: wait, not fail.
    sqlite3_busy_timeout(db_, 5000);
    {
      Statement wal(db_, "PRAGMA journal_mode=WAL");
      if (!wal.step() || wal.text(0) != "wal") {
        throw StoreError("the SQLite store " + path + " cannot use WAL mode");
      }
    }
    exec("PRAGMA synchronous=NORMAL");
    const std::lock_guard lock(mutex_);
    exec("BEGIN IMMEDIATE");
    try {
      exec("CREATE TABLE IF NOT EXISTS conav_schema (version INTEGER NOT NULL)");
      const int at = version_locked();
      if (at > latest_schema_version()) {
        throw StoreError("the SQLite store " + path + " is at schema version " +
                         std::to_string(at) + ", newer than this server's " +
                         std::to_string(latest_schema_version()) + ": upgrade the server");
      }
      for (const Migration& m : migrations()) {
        if (m.version <= at) continue;
        for (const std::string& sql : m.statements) exec(sql);
        exec("DELETE FROM conav_schema");
        exec("INSERT INTO conav_schema (version) VALUES (" + std::to_string(m.version) + ")");
      }
      exec("COMMIT");
    } catch (...) {
      sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
      throw;
    }
  } catch (const StoreError& e) {
    sqlite3_close(db_);
    db_ = nullptr;
    const std::string what = e.what();
    throw StoreError(what.find(path) == std::string::npos ? "the SQLite store " + path + ": " + what
                                                          : what);
  }
}

SqliteStore::~SqliteStore() { sqlite3_close(db_); }

void SqliteStore::exec(const std::string& sql) {
  char* error = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
    std::string why = error ? error : "unknown error";
    sqlite3_free(error);
    throw StoreError("sqlite: " + why);
  }
}

int SqliteStore::version_locked() {
  Statement s(db_, "SELECT MAX(version) FROM conav_schema");
  return s.step() ? s.integer(0) : 0;
}

int SqliteStore::schema_version() {
  const std::lock_guard lock(mutex_);
  return version_locked();
}

void SqliteStore::apply(const session::StoreBatch& batch) {
  if (batch.empty()) return;
  const std::lock_guard lock(mutex_);
  const double now = unix_now_s();
  exec("BEGIN IMMEDIATE");
  try {
    Statement touch(db_, "UPDATE grids SET touched_unix_s = ?2 WHERE id = ?1 RETURNING id");
    Statement put_grid(db_,
                       "INSERT INTO grids (id, cells, touched_unix_s) VALUES (?1, ?2, ?3) "
                       "ON CONFLICT (id) DO UPDATE SET touched_unix_s = excluded.touched_unix_s");
    for (const auto& [id, field] : grids_of(batch)) {
      touch.bind(1, id).bind(2, now);
      bool held = touch.step();
      while (touch.step()) {
      }
      touch.reset();
      // The cells go in only the first time: after that, naming the grid is enough.
      if (!held) put_grid.bind(1, id).bind(2, encode_cells(field->grid().cells)).bind(3, now).run();
    }
    Statement put(db_,
                  "INSERT INTO sessions (id, owner, state, written_unix_s, record, grid_id) "
                  "VALUES (?1, ?2, ?3, ?4, ?5, ?6) ON CONFLICT (id) DO UPDATE SET "
                  "owner = excluded.owner, state = excluded.state, "
                  "written_unix_s = excluded.written_unix_s, record = excluded.record, "
                  "grid_id = excluded.grid_id");
    for (const session::SessionRecord& r : batch.sessions) {
      put.bind(1, r.id)
          .bind(2, r.owner)
          .bind(3, std::string(session::to_string(r.state)))
          .bind(4, r.written_unix_s)
          .bind(5, session::to_json(r))
          .bind_text_or_null(6, grid_id_of(r.map))
          .run();
    }
    Statement remove(db_, "DELETE FROM sessions WHERE id = ?1");
    Statement unlease(db_, "DELETE FROM leases WHERE session_id = ?1");
    for (const std::string& id : batch.removed_sessions) {
      remove.bind(1, id).run();
      unlease.bind(1, id).run();
    }
    Statement put_map(db_,
                      "INSERT INTO maps (id, owner, record, grid_id) VALUES (?1, ?2, ?3, ?4) "
                      "ON CONFLICT (id) DO UPDATE SET owner = excluded.owner, "
                      "record = excluded.record, grid_id = excluded.grid_id");
    for (const session::MapRecord& m : batch.maps) {
      put_map.bind(1, m.id)
          .bind(2, m.owner)
          .bind(3, session::to_json(m))
          .bind_text_or_null(4, grid_id_of(m.map))
          .run();
    }
    Statement remove_map(db_, "DELETE FROM maps WHERE id = ?1");
    for (const std::string& id : batch.removed_maps) remove_map.bind(1, id).run();
    if (!batch.removed_maps.empty() || !batch.removed_sessions.empty()) {
      Statement forget(db_, kForgetGrids);
      forget.bind(1, now - kGridKeepS).run();
    }
    exec("COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

std::vector<session::SessionRecord> SqliteStore::load_sessions(
    std::vector<std::string>* unreadable) {
  const std::lock_guard lock(mutex_);
  Statement s(db_, "SELECT id, record FROM sessions ORDER BY id");
  std::vector<session::SessionRecord> out;
  while (s.step()) {
    try {
      out.push_back(session::session_record_from_json(s.text(1), grids_locked()));
    } catch (const std::invalid_argument&) {
      if (unreadable) unreadable->push_back(s.text(0));
    }
  }
  return out;
}

std::optional<session::SessionRecord> SqliteStore::load_session(const std::string& id) {
  const std::lock_guard lock(mutex_);
  Statement s(db_, "SELECT record FROM sessions WHERE id = ?1");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  try {
    return session::session_record_from_json(s.text(0), grids_locked());
  } catch (const std::invalid_argument& e) {
    throw StoreError("session " + id + " in " + describe() + ": " + e.what());
  }
}

// One file is one server's: leases only keep two servers started on it by mistake from
// driving one robot. The store's clock is this host's.
bool SqliteStore::shared() const { return false; }

namespace {
constexpr const char* kNow = "((julianday('now') - 2440587.5) * 86400.0)";
}  // namespace

bool SqliteStore::acquire_lease(const std::string& id, const std::string& replica, double ttl_s) {
  const std::lock_guard lock(mutex_);
  Statement s(db_, std::string("INSERT INTO leases (session_id, replica, expires_unix_s) "
                               "VALUES (?1, ?2, ") +
                       kNow +
                       " + ?3) ON CONFLICT (session_id) DO UPDATE SET "
                       "replica = excluded.replica, expires_unix_s = excluded.expires_unix_s, "
                       "wanted_unix_s = CASE WHEN leases.replica = excluded.replica THEN "
                       "leases.wanted_unix_s END WHERE leases.replica = excluded.replica OR "
                       "leases.expires_unix_s < " +
                       kNow + " RETURNING replica");
  s.bind(1, id).bind(2, replica).bind(3, ttl_s);
  const bool taken = s.step();
  while (s.step()) {
  }
  return taken;
}

session::SessionStore::Renewal SqliteStore::renew_leases(const std::vector<std::string>& ids,
                                                         const std::string& replica, double ttl_s) {
  Renewal out;
  if (ids.empty()) return out;
  const std::lock_guard lock(mutex_);
  // The ids as a JSON array, read back by json_each: one statement for any number of them.
  std::string list = "[";
  for (const std::string& id : ids) {
    if (list.size() > 1) list += ',';
    list += '"';
    for (const char c : id) {
      if (c == '"' || c == '\\') list += '\\';
      list += c;
    }
    list += '"';
  }
  list += ']';
  Statement s(db_, std::string("UPDATE leases SET expires_unix_s = ") + kNow +
                       " + ?3 WHERE replica = ?2 AND session_id IN "
                       "(SELECT value FROM json_each(?1)) RETURNING session_id, "
                       "COALESCE(wanted_unix_s >= " +
                       kNow + " - 2 * ?3, 0)");
  s.bind(1, list).bind(2, replica).bind(3, ttl_s);
  while (s.step()) {
    out.renewed.push_back(s.text(0));
    if (s.real(1) != 0.0) out.wanted.push_back(out.renewed.back());
  }
  return out;
}

void SqliteStore::release_lease(const std::string& id, const std::string& replica) {
  const std::lock_guard lock(mutex_);
  Statement s(db_, "DELETE FROM leases WHERE session_id = ?1 AND replica = ?2");
  s.bind(1, id).bind(2, replica).run();
}

session::SessionStore::LeaseView SqliteStore::lease_of(const std::string& id) {
  const std::lock_guard lock(mutex_);
  Statement s(db_, std::string("SELECT replica, expires_unix_s - ") + kNow +
                       " FROM leases WHERE session_id = ?1 AND expires_unix_s >= " + kNow);
  s.bind(1, id);
  if (!s.step()) return {};
  return {s.text(0), s.real(1)};
}

session::SessionStore::LeaseView SqliteStore::ask_for_lease(const std::string& id,
                                                            const std::string& replica) {
  const std::lock_guard lock(mutex_);
  Statement s(db_, std::string("UPDATE leases SET wanted_unix_s = ") + kNow +
                       " WHERE session_id = ?1 AND replica <> ?2 AND expires_unix_s >= " + kNow +
                       " RETURNING replica, expires_unix_s - " + kNow);
  s.bind(1, id).bind(2, replica);
  LeaseView out;
  if (s.step()) out = {s.text(0), s.real(1)};
  while (s.step()) {
  }
  return out;
}

std::vector<session::MapRecord> SqliteStore::load_maps() {
  const std::lock_guard lock(mutex_);
  Statement s(db_, "SELECT id, record FROM maps ORDER BY id");
  std::vector<session::MapRecord> out;
  while (s.step()) {
    try {
      out.push_back(session::map_record_from_json(s.text(1), grids_locked()));
    } catch (const std::invalid_argument& e) {
      throw StoreError("map " + s.text(0) + " in " + describe() + ": " + e.what());
    }
  }
  return out;
}

session::GridSource SqliteStore::grids_locked() {
  return [this](const session::GridRef& ref) {
    return shelf_.get(ref, [this](const std::string& id) {
      Statement s(db_, "SELECT cells FROM grids WHERE id = ?1");
      s.bind(1, id);
      return s.step() ? s.text(0) : std::string();
    });
  };
}

}  // namespace conav::store
