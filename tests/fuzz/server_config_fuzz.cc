// libFuzzer: conav-server's config reader (deploy/server.yaml's format).
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "server/app/server_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const conav::app::ServerConfig c = conav::app::parse_server_config(
        std::string(reinterpret_cast<const char*>(data), size), "fuzz");
    (void)conav::app::insecure_reason(c);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
