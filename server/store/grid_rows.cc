#include "server/store/grid_rows.h"

#include <openssl/evp.h>
#include <zlib.h>

#include <chrono>
#include <stdexcept>

#include "server/session/grid_id.h"
#include "server/session/session_store.h"

namespace conav::store {

std::string encode_cells(const std::vector<std::uint8_t>& cells) {
  uLongf packed_size = compressBound(cells.size());
  std::vector<unsigned char> packed(packed_size);
  if (compress2(packed.data(), &packed_size, cells.data(), cells.size(), Z_BEST_SPEED) != Z_OK) {
    throw std::runtime_error("zlib could not compress a grid");
  }
  std::string text(4 * ((packed_size + 2) / 3), '\0');
  const int n = EVP_EncodeBlock(reinterpret_cast<unsigned char*>(text.data()), packed.data(),
                                static_cast<int>(packed_size));
  text.resize(static_cast<std::size_t>(n));
  return text;
}

std::vector<std::uint8_t> decode_cells(std::string_view text, std::size_t count) {
  if (text.empty() || text.size() % 4 != 0) {
    throw std::invalid_argument("grid cells are not base64");
  }
  std::vector<unsigned char> packed(text.size() / 4 * 3);
  const int n = EVP_DecodeBlock(packed.data(), reinterpret_cast<const unsigned char*>(text.data()),
                                static_cast<int>(text.size()));
  if (n < 0) throw std::invalid_argument("grid cells are not base64");
  // EVP_DecodeBlock counts the padding's bytes too.
  std::size_t size = static_cast<std::size_t>(n);
  for (std::size_t i = text.size(); i > 0 && text[i - 1] == '='; --i) --size;
  std::vector<std::uint8_t> cells(count);
  uLongf out = count;
  if (uncompress(cells.data(), &out, packed.data(), size) != Z_OK || out != count) {
    throw std::invalid_argument("grid cells do not inflate to " + std::to_string(count) + " cells");
  }
  return cells;
}

std::shared_ptr<const geometry::DistanceField> GridShelf::get(
    const session::GridRef& ref, const std::function<std::string(const std::string&)>& read) {
  {
    const std::lock_guard lock(mutex_);
    if (auto held = held_[ref.id].lock()) {
      const geometry::OccupancyGrid& g = held->grid();
      // The same cells, but a map may turn them otherwise: share only an identical grid.
      if (g.resolution_m == ref.resolution_m && g.origin == ref.origin &&
          g.unknown_free == ref.unknown_free) {
        return held;
      }
    }
  }
  const std::string text = read(ref.id);
  if (text.empty()) throw std::invalid_argument("the store has no grid " + ref.id);
  geometry::OccupancyGrid grid;
  grid.width = ref.width;
  grid.height = ref.height;
  grid.resolution_m = ref.resolution_m;
  grid.origin = ref.origin;
  grid.unknown_free = ref.unknown_free;
  grid.cells = decode_cells(text, geometry::checked_grid_cells(ref.width, ref.height));
  auto field = std::make_shared<const geometry::DistanceField>(std::move(grid));
  if (session::grid_id(field) != ref.id) {
    throw std::invalid_argument("grid " + ref.id + "'s cells do not hash to its id");
  }
  const std::lock_guard lock(mutex_);
  std::erase_if(held_, [](const auto& h) { return h.second.expired(); });
  held_[ref.id] = field;
  return field;
}

std::string grid_id_of(const geometry::Map& map) {
  return map.grid ? session::grid_id(map.grid) : std::string();
}

double unix_now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::map<std::string, std::shared_ptr<const geometry::DistanceField>> grids_of(
    const session::StoreBatch& batch) {
  std::map<std::string, std::shared_ptr<const geometry::DistanceField>> out;
  for (const session::SessionRecord& r : batch.sessions) {
    if (r.map.grid) out.emplace(session::grid_id(r.map.grid), r.map.grid);
  }
  for (const session::MapRecord& m : batch.maps) {
    if (m.map.grid) out.emplace(session::grid_id(m.map.grid), m.map.grid);
  }
  return out;
}

}  // namespace conav::store
