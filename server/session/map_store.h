#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "server/core/geometry/map.h"
#include "server/session/api_keys.h"
#include "server/session/session_record.h"

namespace conav::session {

/// The server's maps: the built-in scenarios' ("default", "trap"), which everyone may use,
/// and uploaded ones, which belong to the API key that uploaded them (admins see all).
/// Thread-safe. Maps never change once stored, so sessions keep copies: deleting a map ends
/// no session.
class MapStore {
 public:
  /// At most `max_per_owner` uploaded maps per API key.
  explicit MapStore(std::size_t max_per_owner = 100);

  /// Stores a validated map and returns its new id ("map-" and 12 random hex digits).
  /// @throws ServiceError(kInvalidArgument) naming the problem; (kResourceExhausted) when
  ///   `owner` holds its limit.
  std::string upload(const geometry::Map& map, const std::string& name, const Caller& owner);
  /// The map, if `caller` may use it.
  /// @throws ServiceError(kNotFound) for an unknown id, (kPermissionDenied) for another's.
  geometry::Map get(const std::string& id, const Caller& caller) const {
    return entry(id, caller).map;
  }

  struct Entry {
    std::string id;
    std::string name;
    std::string owner;  ///< Empty for the built-ins.
    geometry::Map map;
  };
  /// The map with its name and owner, as get().
  Entry entry(const std::string& id, const Caller& caller) const;
  struct Page {
    std::vector<Entry> maps;
    std::string next_page_token;  ///< Empty on the last page.
  };
  /// The maps `caller` may use, built-ins first, then in upload order: at most `page_size`
  /// (0: kDefaultPageSize; at most kMaxPageSize), and never more than about kMaxPageBytes on
  /// the wire, from `page_token` (a previous page's next_page_token; empty: the first).
  /// @throws ServiceError(kInvalidArgument) for a token this store did not give.
  Page list(const Caller& caller, std::size_t page_size, const std::string& page_token) const;
  /// @throws ServiceError: kNotFound, kPermissionDenied (another's), kFailedPrecondition (a
  ///   built-in).
  void remove(const std::string& id, const Caller& caller);
  /// Uploaded maps held.
  std::size_t uploaded() const;

  /// Told of every upload and removal (called under the store's lock: queue, never block),
  /// so a session store keeps them. Set before serving.
  struct Listener {
    std::function<void(MapRecord)> stored;
    std::function<void(const std::string& id)> removed;
  };
  void set_listener(Listener listener) { listener_ = std::move(listener); }
  /// Puts back a map a session store kept (at start), after the ones held; nothing when its
  /// id is held already.
  void restore(const MapRecord& map);

  static constexpr std::size_t kDefaultPageSize = 50;
  static constexpr std::size_t kMaxPageSize = 1000;
  /// Under gRPC's default 4 MiB message limit, with room to spare: a client with default
  /// settings can always read a page.
  static constexpr std::size_t kMaxPageBytes = 3 * 1024 * 1024;

 private:
  static bool may_use(const Entry& e, const Caller& caller);

  const std::size_t max_per_owner_;
  mutable std::mutex mutex_;
  std::map<std::uint64_t, Entry> maps_;  ///< By order of storing: the built-ins first.
  std::uint64_t next_ = 0;
  Listener listener_;
};

}  // namespace conav::session
