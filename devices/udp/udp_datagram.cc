#include "devices/udp/udp_datagram.h"

#include <cmath>
#include <cstring>
#include <string_view>

#include "server/core/common/crc32.h"

namespace conav::devices::udp {
namespace {

constexpr std::uint32_t kMagic = 0x31564E43;  // "CNV1" read little-endian.
constexpr std::uint8_t kVersion = 1;

std::uint32_t crc32(const std::uint8_t* data, std::size_t n) {
  return conav::crc32(0, std::string_view(reinterpret_cast<const char*>(data), n));
}

template <class T>
void put(Bytes& b, std::size_t at, T v) {
  // The wire is little-endian; so is every machine conav targets (x86-64, arm64).
  std::memcpy(b.data() + at, &v, sizeof(T));
}

template <class T>
T get(std::span<const std::uint8_t> b, std::size_t at) {
  T v;
  std::memcpy(&v, b.data() + at, sizeof(T));
  return v;
}

}  // namespace

Bytes encode(const Datagram& d) {
  Bytes b{};
  put<std::uint32_t>(b, 0, kMagic);
  put<std::uint8_t>(b, 4, kVersion);
  put<std::uint8_t>(b, 5, static_cast<std::uint8_t>(d.kind));
  put<std::uint64_t>(b, 8, d.seq);
  put<std::int64_t>(b, 16, d.stamp_ns);
  for (int i = 0; i < 3; ++i) put<double>(b, 24 + 8 * static_cast<std::size_t>(i), d.payload[i]);
  put<std::uint8_t>(b, 48, d.button ? 1 : 0);
  put<std::uint32_t>(b, 52, crc32(b.data(), 52));
  return b;
}

Decoded decode(std::span<const std::uint8_t> b) {
  Decoded out;
  const auto fail = [&](Malformed m) {
    out.reason = m;
    return out;
  };
  if (b.size() != kDatagramSize) return fail(Malformed::kSize);
  if (get<std::uint32_t>(b, 0) != kMagic) return fail(Malformed::kMagic);
  if (get<std::uint8_t>(b, 4) != kVersion) return fail(Malformed::kVersion);
  const auto kind = get<std::uint8_t>(b, 5);
  if (kind != 1 && kind != 2) return fail(Malformed::kKind);
  if (get<std::uint32_t>(b, 52) != crc32(b.data(), 52)) return fail(Malformed::kChecksum);
  Datagram d;
  d.kind = static_cast<Kind>(kind);
  d.seq = get<std::uint64_t>(b, 8);
  d.stamp_ns = get<std::int64_t>(b, 16);
  for (int i = 0; i < 3; ++i) d.payload[i] = get<double>(b, 24 + 8 * static_cast<std::size_t>(i));
  d.button = (get<std::uint8_t>(b, 48) & 1) != 0;
  if (!d.payload.allFinite()) return fail(Malformed::kNonFinite);
  const double limit = d.kind == Kind::kStylus ? 1.0 : 100.0;
  if (d.payload.cwiseAbs().maxCoeff() > limit) return fail(Malformed::kOutOfRange);
  out.datagram = d;
  return out;
}

std::optional<Datagram> Receiver::accept(std::span<const std::uint8_t> bytes, Kind expected,
                                         std::int64_t received_ns) {
  const Decoded d = decode(bytes);
  if (!d.datagram || d.datagram->kind != expected) {
    ++counts_.malformed;
    return std::nullopt;
  }
  if (last_seq_ && d.datagram->seq <= *last_seq_) {
    ++counts_.reordered;
    return std::nullopt;
  }
  const std::int64_t offset = received_ns - d.datagram->stamp_ns;
  if (!min_offset_ns_ || offset < *min_offset_ns_) min_offset_ns_ = offset;
  if (offset - *min_offset_ns_ > max_delay_ns_) {
    ++counts_.stale;
    last_seq_ = d.datagram->seq;  // Newer than what came before: later ones must beat it.
    return std::nullopt;
  }
  last_seq_ = d.datagram->seq;
  ++counts_.accepted;
  return d.datagram;
}

}  // namespace conav::devices::udp
