#include "server/session/grid_id.h"

#include <openssl/evp.h>

#include <array>
#include <map>
#include <mutex>
#include <stdexcept>

namespace conav::session {
namespace {

std::string sha256_hex(const geometry::OccupancyGrid& g) {
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
  unsigned int len = 0;
  const std::uint32_t size[2] = {g.width, g.height};
  const bool ok = ctx != nullptr && EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr) == 1 &&
                  EVP_DigestUpdate(ctx, size, sizeof size) == 1 &&
                  EVP_DigestUpdate(ctx, g.cells.data(), g.cells.size()) == 1 &&
                  EVP_DigestFinal_ex(ctx, digest.data(), &len) == 1;
  EVP_MD_CTX_free(ctx);
  if (!ok) throw std::runtime_error("SHA-256 failed");
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < len; ++i) {
    out += kDigits[digest[i] >> 4];
    out += kDigits[digest[i] & 0xF];
  }
  return out;
}

}  // namespace

std::string grid_id(const std::shared_ptr<const geometry::DistanceField>& field) {
  struct Known {
    std::weak_ptr<const geometry::DistanceField> field;
    std::string id;
  };
  static std::mutex mutex;
  static std::map<const geometry::DistanceField*, Known> known;
  {
    const std::lock_guard lock(mutex);
    const auto it = known.find(field.get());
    if (it != known.end() && it->second.field.lock() == field) return it->second.id;
  }
  std::string id = sha256_hex(field->grid());  // Outside the lock: it is the slow part.
  const std::lock_guard lock(mutex);
  std::erase_if(known, [](const auto& k) { return k.second.field.expired(); });
  known[field.get()] = {field, id};
  return id;
}

}  // namespace conav::session
