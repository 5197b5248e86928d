#pragma once

#include <string>
#include <utility>
#include <vector>

#include "server/session/session_record.h"
#include "server/session/session_store.h"

namespace conav::session {

/// What a server takes up from its store when it starts (SessionManager::use_store): the
/// uploaded maps, the sessions to build again with how long each has been idle (downtime
/// counts: a session streaming when its server stopped has been idle since its last record),
/// and those idle past the TTL, to be deleted. A shared store's sessions are not taken up
/// here: any replica loads one when asked for it. Deciding only; the manager builds.
struct StoreTakeUp {
  std::vector<MapRecord> maps;
  std::vector<std::pair<SessionRecord, double>> sessions;  ///< The record, idle seconds.
  std::vector<std::string> expired;                        ///< Ids idle past the TTL.
  std::vector<std::string> unreadable;                     ///< Ids whose record is garbled.

  /// Reads `store` at `now_unix_s`. @throws StoreError when the store cannot be read.
  static StoreTakeUp read(SessionStore& store, double idle_ttl_s, double now_unix_s);
};

/// How long a stored session has been idle at `now_unix_s` (s, >= 0).
double idle_seconds(const SessionRecord& record, double now_unix_s);

}  // namespace conav::session
