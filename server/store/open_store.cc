#include "server/store/open_store.h"

#include <stdexcept>

#include "server/store/postgres_store.h"
#include "server/store/sqlite_store.h"

namespace conav::store {

std::unique_ptr<session::SessionStore> open_store(const std::string& url) {
  constexpr std::string_view kSqlite = "sqlite://";
  if (url.starts_with(kSqlite)) {
    const std::string path = url.substr(kSqlite.size());
    if (path.empty()) throw std::invalid_argument("store: sqlite:// needs a file path");
    return std::make_unique<SqliteStore>(path);
  }
  if (url.starts_with("postgresql://") || url.starts_with("postgres://")) {
    return std::make_unique<PostgresStore>(url);
  }
  throw std::invalid_argument(
      "store must be sqlite:///PATH or postgresql://USER@HOST:PORT/DB, got '" + redact_url(url) +
      "'");
}

}  // namespace conav::store
