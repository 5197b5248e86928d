#pragma once

#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "server/core/geometry/map.h"

namespace conav::session {

/// The server's maps: the built-in scenarios' ("default", "trap") and uploaded ones.
/// Thread-safe. Maps are never changed once stored, so sessions may keep copies.
class MapStore {
 public:
  MapStore();

  /// Stores a validated map and returns its new id ("map-N").
  /// @throws ServiceError(kInvalidArgument) naming the problem; (kResourceExhausted) past
  ///   `max_maps`.
  std::string upload(const geometry::Map& map, const std::string& name);

  std::optional<geometry::Map> get(const std::string& id) const;

  struct Entry {
    std::string id;
    std::string name;
    geometry::Map map;
  };
  std::vector<Entry> list() const;

  static constexpr std::size_t kMaxMaps = 1000;

 private:
  mutable std::mutex mutex_;
  std::vector<Entry> maps_;
  std::size_t next_id_ = 1;
};

}  // namespace conav::session
