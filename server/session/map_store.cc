#include "server/session/map_store.h"

#include "server/core/geometry/scenario.h"
#include "server/session/service_error.h"

namespace conav::session {

MapStore::MapStore() {
  for (const std::string& name : geometry::builtin_scenario_names()) {
    maps_.push_back({name, name, geometry::builtin_scenario(name).map});
  }
}

std::string MapStore::upload(const geometry::Map& map, const std::string& name) {
  try {
    geometry::validate_map(map);
  } catch (const std::invalid_argument& e) {
    throw ServiceError(ErrorCode::kInvalidArgument, e.what());
  }
  const std::lock_guard lock(mutex_);
  if (maps_.size() >= kMaxMaps) {
    throw ServiceError(ErrorCode::kResourceExhausted,
                       "the server holds its limit of " + std::to_string(kMaxMaps) + " maps");
  }
  std::string id = "map-" + std::to_string(next_id_++);
  maps_.push_back({id, name, map});
  return id;
}

std::optional<geometry::Map> MapStore::get(const std::string& id) const {
  const std::lock_guard lock(mutex_);
  for (const Entry& e : maps_) {
    if (e.id == id) return e.map;
  }
  return std::nullopt;
}

std::vector<MapStore::Entry> MapStore::list() const {
  const std::lock_guard lock(mutex_);
  return maps_;
}

}  // namespace conav::session
