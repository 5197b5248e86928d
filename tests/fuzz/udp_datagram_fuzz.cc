// libFuzzer: the UDP stylus/force datagram decoder. Whatever arrives, a datagram it accepts is
// finite and in range, and encodes back to the same bytes.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <algorithm>

#include "devices/udp/udp_datagram.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace udp = conav::devices::udp;
  const udp::Decoded d = udp::decode(std::span<const std::uint8_t>(data, size));
  if (!d.datagram) return 0;
  if (!d.datagram->payload.allFinite()) std::abort();
  const udp::Bytes again = udp::encode(*d.datagram);
  if (again.size() != size || !std::equal(again.begin(), again.end(), data)) std::abort();
  return 0;
}
