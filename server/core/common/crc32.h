#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace conav {

/// CRC-32 (IEEE 802.3, reflected, as zlib's crc32 and MCAP's), continuing from `crc` (0 to
/// start): the UDP datagram's checksum and the recordings' chunk and summary CRCs.
inline std::uint32_t crc32(std::uint32_t crc, std::string_view bytes) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  crc = ~crc;
  for (const char ch : bytes)
    crc = table[(crc ^ static_cast<std::uint8_t>(ch)) & 0xff] ^ (crc >> 8);
  return ~crc;
}

}  // namespace conav
