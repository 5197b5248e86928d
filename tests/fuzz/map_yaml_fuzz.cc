// libFuzzer: the map YAML reader. Malformed text must be refused with std::invalid_argument,
// never crash, hang or throw anything else.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "server/config/map_yaml.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    conav::config::parse_map_yaml(std::string(reinterpret_cast<const char*>(data), size), "fuzz");
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
