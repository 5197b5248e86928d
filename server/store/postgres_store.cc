#include "server/store/postgres_store.h"

#include <cstring>

#include <pqxx/pqxx>

#include "server/store/grid_rows.h"
#include "server/store/migrations.h"

namespace conav::store {
namespace {

using session::StoreError;

/// Any number: the key of the advisory lock that serialises migrations between replicas.
constexpr long long kMigrationLock = 0x636f6e6176;  // "conav"

}  // namespace

struct PostgresStore::Connection {
  explicit Connection(const std::string& url) : c(url) {}
  pqxx::connection c;
};

template <class F>
auto PostgresStore::guarded(const char* what, F&& f) {
  try {
    if (!conn_ || !conn_->c.is_open()) conn_ = std::make_unique<Connection>(url_);
    return f(conn_->c);
  } catch (const StoreError&) {
    throw;
  } catch (const pqxx::broken_connection& e) {
    conn_.reset();
    throw StoreError(shown_ + ": " + what + ": no connection: " + e.what());
  } catch (const std::exception& e) {
    // After an error mid-transaction the connection may be unusable: start afresh.
    conn_.reset();
    std::string why = e.what();
    while (!why.empty() && why.back() == '\n') why.pop_back();
    throw StoreError(shown_ + ": " + what + ": " + why);
  }
}

std::string redact_url(const std::string& url) {
  const std::size_t scheme = url.find("://");
  const std::size_t at = url.find('@', scheme == std::string::npos ? 0 : scheme + 3);
  if (scheme == std::string::npos || at == std::string::npos) return url;
  const std::size_t colon = url.find(':', scheme + 3);
  if (colon == std::string::npos || colon > at) return url;
  return url.substr(0, colon + 1) + "***" + url.substr(at);
}

PostgresStore::PostgresStore(const std::string& url) : url_(url), shown_(redact_url(url)) {
  // A server that does not answer must not hang the start: libpq waits for ever by default.
  // Nor a call on a link that died under it (the peer gone, a partition): TCP would retry
  // for about 15 minutes, holding the lease keeper and the writer that long. tcp_user_timeout
  // ends a call whose bytes go unacknowledged for 5 s; keepalives find a dead idle link. The
  // URL's own settings win.
  for (const char* setting : {"connect_timeout=5", "tcp_user_timeout=5000", "keepalives_idle=5",
                              "keepalives_interval=2", "keepalives_count=2"}) {
    const std::string name(setting, std::strchr(setting, '=') + 1);
    if (url_.find(name) != std::string::npos) continue;
    url_ += url_.find('?') == std::string::npos ? '?' : '&';
    url_ += setting;
  }
  const std::lock_guard lock(mutex_);
  guarded("migrate", [&](pqxx::connection& c) {
    pqxx::work w(c);
    w.exec_params("SELECT pg_advisory_xact_lock($1)", kMigrationLock);
    w.exec("CREATE TABLE IF NOT EXISTS conav_schema (version INTEGER NOT NULL)");
    const pqxx::result r = w.exec("SELECT COALESCE(MAX(version), 0) FROM conav_schema");
    const int at = r[0][0].as<int>();
    if (at > latest_schema_version()) {
      throw StoreError(shown_ + " is at schema version " + std::to_string(at) +
                       ", newer than this server's " + std::to_string(latest_schema_version()) +
                       ": upgrade the server");
    }
    for (const Migration& m : migrations()) {
      if (m.version <= at) continue;
      for (const std::string& sql : m.statements) w.exec(sql);
      w.exec("DELETE FROM conav_schema");
      w.exec_params("INSERT INTO conav_schema (version) VALUES ($1)", m.version);
    }
    w.commit();
    return 0;
  });
}

PostgresStore::~PostgresStore() = default;

void PostgresStore::apply(const session::StoreBatch& batch) {
  if (batch.empty()) return;
  const std::lock_guard lock(mutex_);
  guarded("write", [&](pqxx::connection& c) {
    pqxx::work w(c);
    const double now = unix_now_s();
    for (const auto& [id, field] : grids_of(batch)) {
      // The cells go in only the first time: after that, naming the grid is enough.
      const pqxx::result touched =
          w.exec_params("UPDATE grids SET touched_unix_s = $2 WHERE id = $1 RETURNING id", id, now);
      if (touched.empty()) {
        w.exec_params(
            "INSERT INTO grids (id, cells, touched_unix_s) VALUES ($1, $2, $3) "
            "ON CONFLICT (id) DO UPDATE SET touched_unix_s = excluded.touched_unix_s",
            id, encode_cells(field->grid().cells), now);
      }
    }
    const auto grid_column = [](const geometry::Map& m) {
      const std::string id = grid_id_of(m);
      return id.empty() ? std::optional<std::string>() : std::optional(id);
    };
    for (const session::SessionRecord& r : batch.sessions) {
      // Fenced by the lease: a replica's copy never replaces the record while another
      // replica's lease row stands (held, or run out but not yet taken over or given up).
      // A replica back from a stop, or whose link hung, writes nothing over the record of
      // the replica that took the session meanwhile; the row is dropped, not an error.
      w.exec_params(
          "INSERT INTO sessions (id, owner, state, written_unix_s, record, grid_id) "
          "VALUES ($1, $2, $3, $4, $5, $6) ON CONFLICT (id) DO UPDATE SET "
          "owner = excluded.owner, state = excluded.state, "
          "written_unix_s = excluded.written_unix_s, record = excluded.record, "
          "grid_id = excluded.grid_id WHERE NOT EXISTS (SELECT 1 FROM leases "
          "WHERE leases.session_id = excluded.id AND leases.replica <> $7)",
          r.id, r.owner, std::string(session::to_string(r.state)), r.written_unix_s,
          session::to_json(r), grid_column(r.map), r.written_by);
    }
    for (const std::string& id : batch.removed_sessions) {
      w.exec_params("DELETE FROM sessions WHERE id = $1", id);
      w.exec_params("DELETE FROM leases WHERE session_id = $1", id);
    }
    for (const session::MapRecord& m : batch.maps) {
      w.exec_params(
          "INSERT INTO maps (id, owner, record, grid_id) VALUES ($1, $2, $3, $4) "
          "ON CONFLICT (id) DO UPDATE SET owner = excluded.owner, record = excluded.record, "
          "grid_id = excluded.grid_id",
          m.id, m.owner, session::to_json(m), grid_column(m.map));
    }
    for (const std::string& id : batch.removed_maps) {
      w.exec_params("DELETE FROM maps WHERE id = $1", id);
    }
    if (!batch.removed_maps.empty() || !batch.removed_sessions.empty()) {
      w.exec_params(kForgetGrids, now - kGridKeepS);
    }
    w.commit();
    return 0;
  });
}

std::vector<session::SessionRecord> PostgresStore::load_sessions(
    std::vector<std::string>* unreadable) {
  const std::lock_guard lock(mutex_);
  return guarded("read sessions", [&](pqxx::connection& c) {
    pqxx::read_transaction t(c);
    std::vector<session::SessionRecord> out;
    for (const auto& row : t.exec("SELECT id, record FROM sessions ORDER BY id")) {
      try {
        out.push_back(session::session_record_from_json(row[1].as<std::string>(), grids(t)));
      } catch (const std::invalid_argument&) {
        if (unreadable) unreadable->push_back(row[0].as<std::string>());
      }
    }
    return out;
  });
}

std::optional<session::SessionRecord> PostgresStore::load_session(const std::string& id) {
  const std::lock_guard lock(mutex_);
  return guarded("read a session", [&](pqxx::connection& c) {
    pqxx::read_transaction t(c);
    const pqxx::result r = t.exec_params("SELECT record FROM sessions WHERE id = $1", id);
    if (r.empty()) return std::optional<session::SessionRecord>();
    try {
      return std::optional(session::session_record_from_json(r[0][0].as<std::string>(), grids(t)));
    } catch (const std::invalid_argument& e) {
      throw StoreError("session " + id + " in " + shown_ + ": " + e.what());
    }
  });
}

std::vector<session::MapRecord> PostgresStore::load_maps() {
  const std::lock_guard lock(mutex_);
  return guarded("read maps", [&](pqxx::connection& c) {
    pqxx::read_transaction t(c);
    std::vector<session::MapRecord> out;
    for (const auto& row : t.exec("SELECT id, record FROM maps ORDER BY id")) {
      try {
        out.push_back(session::map_record_from_json(row[1].as<std::string>(), grids(t)));
      } catch (const std::invalid_argument& e) {
        throw StoreError("map " + row[0].as<std::string>() + " in " + shown_ + ": " + e.what());
      }
    }
    return out;
  });
}

session::GridSource PostgresStore::grids(pqxx::transaction_base& t) {
  return [this, &t](const session::GridRef& ref) {
    return shelf_.get(ref, [&t](const std::string& id) {
      const pqxx::result r = t.exec_params("SELECT cells FROM grids WHERE id = $1", id);
      return r.empty() ? std::string() : r[0][0].as<std::string>();
    });
  };
}

bool PostgresStore::shared() const { return true; }

namespace {
// The database's clock, not the replicas': theirs may disagree, its is one.
constexpr const char* kNow = "extract(epoch from clock_timestamp())";
}  // namespace

bool PostgresStore::acquire_lease(const std::string& id, const std::string& replica, double ttl_s) {
  const std::lock_guard lock(mutex_);
  return guarded("take a lease", [&](pqxx::connection& c) {
    pqxx::work w(c);
    const pqxx::result r = w.exec_params(
        std::string("INSERT INTO leases (session_id, replica, expires_unix_s) VALUES ($1, $2, ") +
            kNow +
            " + $3) ON CONFLICT (session_id) DO UPDATE SET replica = excluded.replica, "
            "expires_unix_s = excluded.expires_unix_s, wanted_unix_s = CASE WHEN "
            "leases.replica = excluded.replica THEN leases.wanted_unix_s END "
            "WHERE leases.replica = excluded.replica "
            "OR leases.expires_unix_s < " +
            kNow + " RETURNING replica",
        id, replica, ttl_s);
    w.commit();
    return !r.empty();
  });
}

session::SessionStore::Renewal PostgresStore::renew_leases(const std::vector<std::string>& ids,
                                                           const std::string& replica,
                                                           double ttl_s) {
  Renewal out;
  if (ids.empty()) return out;
  const std::lock_guard lock(mutex_);
  return guarded("renew leases", [&](pqxx::connection& c) {
    pqxx::work w(c);
    // A text[] literal: session ids are "s" and hex digits, but quote them all the same.
    std::string list = "{";
    for (const std::string& id : ids) {
      if (list.size() > 1) list += ',';
      list += '"';
      for (const char ch : id) {
        if (ch == '"' || ch == '\\') list += '\\';
        list += ch;
      }
      list += '"';
    }
    list += '}';
    const pqxx::result r = w.exec_params(
        std::string("UPDATE leases SET expires_unix_s = ") + kNow +
            " + $3 WHERE replica = $2 AND session_id = ANY($1::text[]) RETURNING session_id, "
            "COALESCE(wanted_unix_s >= " +
            kNow + " - 2 * $3, false)",
        list, replica, ttl_s);
    w.commit();
    for (const auto& row : r) {
      out.renewed.push_back(row[0].as<std::string>());
      if (row[1].as<bool>()) out.wanted.push_back(out.renewed.back());
    }
    return out;
  });
}

void PostgresStore::release_lease(const std::string& id, const std::string& replica) {
  const std::lock_guard lock(mutex_);
  guarded("release a lease", [&](pqxx::connection& c) {
    pqxx::work w(c);
    w.exec_params("DELETE FROM leases WHERE session_id = $1 AND replica = $2", id, replica);
    w.commit();
    return 0;
  });
}

session::SessionStore::LeaseView PostgresStore::lease_of(const std::string& id) {
  const std::lock_guard lock(mutex_);
  return guarded("read a lease", [&](pqxx::connection& c) {
    pqxx::read_transaction t(c);
    const pqxx::result r = t.exec_params(std::string("SELECT replica, expires_unix_s - ") + kNow +
                                             " FROM leases WHERE session_id = $1 AND "
                                             "expires_unix_s >= " +
                                             kNow,
                                         id);
    if (r.empty()) return LeaseView{};
    return LeaseView{r[0][0].as<std::string>(), r[0][1].as<double>()};
  });
}

session::SessionStore::LeaseView PostgresStore::ask_for_lease(const std::string& id,
                                                              const std::string& replica) {
  const std::lock_guard lock(mutex_);
  return guarded("ask for a lease", [&](pqxx::connection& c) {
    pqxx::work w(c);
    const pqxx::result r =
        w.exec_params(std::string("UPDATE leases SET wanted_unix_s = ") + kNow +
                          " WHERE session_id = $1 AND replica <> $2 AND expires_unix_s >= " + kNow +
                          " RETURNING replica, expires_unix_s - " + kNow,
                      id, replica);
    w.commit();
    if (r.empty()) return LeaseView{};
    return LeaseView{r[0][0].as<std::string>(), r[0][1].as<double>()};
  });
}

int PostgresStore::schema_version() {
  const std::lock_guard lock(mutex_);
  return guarded("read the schema version", [&](pqxx::connection& c) {
    pqxx::read_transaction t(c);
    return t.exec("SELECT COALESCE(MAX(version), 0) FROM conav_schema")[0][0].as<int>();
  });
}

}  // namespace conav::store
