#include "server/session/store_take_up.h"

#include <algorithm>

namespace conav::session {

double idle_seconds(const SessionRecord& r, double now_unix_s) {
  // A session streaming when the server stopped has been idle since its last record.
  const double since = r.idle_since_unix_s > 0.0 ? r.idle_since_unix_s : r.written_unix_s;
  return std::max(0.0, now_unix_s - since);
}

StoreTakeUp StoreTakeUp::read(SessionStore& store, double idle_ttl_s, double now_unix_s) {
  StoreTakeUp t;
  t.maps = store.load_maps();
  if (store.shared())
    return t;  // Loaded when asked for (SessionManager::find), by the replica asked.
  for (SessionRecord& r : store.load_sessions(&t.unreadable)) {
    const double idle_s = idle_seconds(r, now_unix_s);
    if (idle_s > idle_ttl_s) {
      t.expired.push_back(r.id);
    } else {
      t.sessions.emplace_back(std::move(r), idle_s);
    }
  }
  return t;
}

}  // namespace conav::session
