#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "server/session/session_store.h"

namespace conav::store {

/// A grid's cells as the grids table keeps them: zlib-deflated, then base64 (text, so both
/// back ends run the same SQL). A SLAM map is mostly runs of free and unknown: 4,000 x 4,000
/// cells of an office take a few hundred KiB.
std::string encode_cells(const std::vector<std::uint8_t>& cells);
/// @throws std::invalid_argument when `text` is not what encode_cells wrote or does not hold
///   exactly `count` cells.
std::vector<std::uint8_t> decode_cells(std::string_view text, std::size_t count);

/// The grids one store has read, so that every map and session record naming a grid shares
/// one distance field (16 sessions on one 2,000 x 2,000 map hold it once), and so that each
/// grid is checked against its id when read. Thread-safe.
class GridShelf {
 public:
  /// The field for `ref`: the one already held, or one built from `read(id)`'s cells (the
  /// grids table's text; empty when it has no such row).
  /// @throws std::invalid_argument when there is no row, the cells do not fit `ref`, or they
  ///   do not hash to ref.id.
  std::shared_ptr<const geometry::DistanceField> get(
      const session::GridRef& ref, const std::function<std::string(const std::string& id)>& read);

 private:
  std::mutex mutex_;
  std::map<std::string, std::weak_ptr<const geometry::DistanceField>> held_;
};

/// Every distinct grid `batch`'s records use, by id: what the writer puts in the grids table.
std::map<std::string, std::shared_ptr<const geometry::DistanceField>> grids_of(
    const session::StoreBatch& batch);

/// The grid a record's map names, for its grid_id column ("" when it has none: NULL).
std::string grid_id_of(const geometry::Map& map);

/// A grid no map or session has named for this long is deleted: long enough that a
/// transaction on another replica that is about to name it again has committed.
inline constexpr double kGridKeepS = 3600.0;
/// Deletes the grids no map or session names that were last named before $1 (Unix time, s).
/// Both back ends take it ($1 is a parameter to SQLite too).
inline constexpr const char* kForgetGrids =
    "DELETE FROM grids WHERE touched_unix_s < $1"
    " AND id NOT IN (SELECT grid_id FROM maps WHERE grid_id IS NOT NULL)"
    " AND id NOT IN (SELECT grid_id FROM sessions WHERE grid_id IS NOT NULL)";

/// This host's clock, Unix time in seconds (grids' touched_unix_s).
double unix_now_s();

}  // namespace conav::store
