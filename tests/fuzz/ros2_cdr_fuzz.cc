// libFuzzer: the CDR decoders conav-ctl replay and convert run on ros2-profile recordings
// from anywhere. The first byte picks the message type; a malformed message must be refused
// with std::runtime_error, never crash, over-allocate or read out of bounds.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "server/mcap/ros2_messages.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view cdr(reinterpret_cast<const char*>(data) + 1, size - 1);
  using namespace conav::mcap::ros2;
  try {
    switch (data[0] % 8) {
      case 0:
        (void)decode_odometry(cdr);
        break;
      case 1:
        (void)decode_twist(cdr);
        break;
      case 2:
        (void)decode_twist_stamped(cdr);
        break;
      case 3:
        (void)decode_wrench_stamped(cdr);
        break;
      case 4:
        (void)decode_tf(cdr);
        break;
      case 5:
        (void)decode_path(cdr);
        break;
      case 6:
        (void)decode_markers(cdr);
        break;
      case 7:
        (void)decode_occupancy_grid(cdr);
        break;
    }
  } catch (const std::runtime_error&) {
  }
  return 0;
}
