#pragma once

#include <memory>
#include <string>

#include "server/session/session_store.h"

namespace conav::store {

/// The store a config's `store:` names: `sqlite://PATH` (so sqlite:///var/lib/conav/x.db
/// for an absolute path) or `postgresql://USER@HOST:PORT/DB` (also postgres://).
/// @throws std::invalid_argument for another scheme; session::StoreError when the store
///   cannot be opened or migrated.
std::unique_ptr<session::SessionStore> open_store(const std::string& url);

}  // namespace conav::store
