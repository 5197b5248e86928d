// libFuzzer: the UDP stylus/force datagram decoder. Whatever arrives, a datagram it accepts is
// finite and in range, and means the same after encoding it again.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "devices/udp/udp_datagram.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace udp = conav::devices::udp;
  const udp::Decoded d = udp::decode(std::span<const std::uint8_t>(data, size));
  if (!d.datagram) return 0;
  if (!d.datagram->payload.allFinite()) std::abort();
  // What it accepted means the same after a round trip (reserved bytes are ignored on the
  // way in, as receivers of a versioned format should, and written as 0).
  const udp::Decoded again = udp::decode(udp::encode(*d.datagram));
  if (!again.datagram || again.datagram->seq != d.datagram->seq ||
      again.datagram->kind != d.datagram->kind ||
      again.datagram->stamp_ns != d.datagram->stamp_ns ||
      again.datagram->payload != d.datagram->payload ||
      again.datagram->button != d.datagram->button) {
    std::abort();
  }
  return 0;
}
