#include "server/session/map_store.h"

#include <charconv>

#include "server/core/geometry/scenario.h"
#include "server/session/credentials.h"
#include "server/session/service_error.h"

namespace conav::session {
namespace {

/// About what one map takes on the wire: three doubles an obstacle, and its header.
std::size_t wire_bytes(const geometry::Map& m) { return 64 + 30 * m.obstacles.size(); }

}  // namespace

MapStore::MapStore(std::size_t max_per_owner) : max_per_owner_(max_per_owner) {
  for (const std::string& name : geometry::builtin_scenario_names()) {
    maps_[next_++] = {name, name, "", geometry::builtin_scenario(name).map};
  }
}

bool MapStore::may_use(const Entry& e, const Caller& caller) {
  return e.owner.empty() || caller.role == Role::kAdmin || e.owner == caller.name;
}

std::string MapStore::upload(const geometry::Map& map, const std::string& name,
                             const Caller& owner) {
  try {
    geometry::validate_map(map);
  } catch (const std::invalid_argument& e) {
    throw ServiceError(ErrorCode::kInvalidArgument, e.what());
  }
  const std::lock_guard lock(mutex_);
  std::size_t held = 0;
  for (const auto& [seq, e] : maps_) held += e.owner == owner.name ? 1 : 0;
  if (held >= max_per_owner_) {
    throw ServiceError(ErrorCode::kResourceExhausted, "'" + owner.name + "' holds its limit of " +
                                                          std::to_string(max_per_owner_) +
                                                          " maps; DeleteMap some first");
  }
  const std::uint64_t seq = next_++;
  // Drawn, not counted: several servers on one store never give two maps one id.
  std::string id = "map-";  // Appended: GCC 12 warns falsely (-Wrestrict) on "map-" + string.
  id += random_hex(6);
  maps_[seq] = {id, name, owner.name, map};
  if (listener_.stored) listener_.stored(MapRecord{id, name, owner.name, map});
  return id;
}

MapStore::Entry MapStore::entry(const std::string& id, const Caller& caller) const {
  const std::lock_guard lock(mutex_);
  for (const auto& [seq, e] : maps_) {
    if (e.id != id) continue;
    if (!may_use(e, caller)) {
      throw ServiceError(ErrorCode::kPermissionDenied, "map '" + id + "' belongs to another key");
    }
    return e;
  }
  throw ServiceError(ErrorCode::kNotFound,
                     "no map '" + id + "'; ListMaps shows the ids (built-ins: default, trap)");
}

MapStore::Page MapStore::list(const Caller& caller, std::size_t page_size,
                              const std::string& page_token) const {
  std::uint64_t from = 0;
  if (!page_token.empty()) {
    const char* end = page_token.data() + page_token.size();
    const auto [ptr, ec] = std::from_chars(page_token.data() + 1, end, from);
    if (page_token[0] != 'p' || ec != std::errc() || ptr != end) {
      throw ServiceError(ErrorCode::kInvalidArgument,
                         "page_token '" + page_token + "' is not one ListMaps gave");
    }
  }
  const std::size_t size =
      page_size == 0 ? kDefaultPageSize : std::min<std::size_t>(page_size, kMaxPageSize);
  Page page;
  std::size_t bytes = 0;
  const std::lock_guard lock(mutex_);
  for (auto it = maps_.lower_bound(from); it != maps_.end(); ++it) {
    if (!may_use(it->second, caller)) continue;
    const std::size_t b = wire_bytes(it->second.map);
    if (page.maps.size() == size || (!page.maps.empty() && bytes + b > kMaxPageBytes)) {
      page.next_page_token = 'p';
      page.next_page_token += std::to_string(it->first);
      break;
    }
    bytes += b;
    page.maps.push_back(it->second);
  }
  return page;
}

void MapStore::remove(const std::string& id, const Caller& caller) {
  const std::lock_guard lock(mutex_);
  for (auto it = maps_.begin(); it != maps_.end(); ++it) {
    if (it->second.id != id) continue;
    if (it->second.owner.empty()) {
      throw ServiceError(ErrorCode::kFailedPrecondition, "map '" + id + "' is built in");
    }
    if (!may_use(it->second, caller)) {
      throw ServiceError(ErrorCode::kPermissionDenied, "map '" + id + "' belongs to another key");
    }
    maps_.erase(it);
    if (listener_.removed) listener_.removed(id);
    return;
  }
  throw ServiceError(ErrorCode::kNotFound, "no map '" + id + "'");
}

void MapStore::restore(const MapRecord& r) {
  const std::lock_guard lock(mutex_);
  for (const auto& [seq, e] : maps_) {
    if (e.id == r.id) return;
  }
  maps_[next_++] = {r.id, r.name, r.owner, r.map};
}

std::size_t MapStore::uploaded() const {
  const std::lock_guard lock(mutex_);
  std::size_t n = 0;
  for (const auto& [seq, e] : maps_) n += e.owner.empty() ? 0 : 1;
  return n;
}

}  // namespace conav::session
