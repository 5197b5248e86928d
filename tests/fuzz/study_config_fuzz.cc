// libFuzzer: the study config reader (deploy/study.yaml's format).
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "server/config/study_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    conav::config::parse_study_yaml(std::string(reinterpret_cast<const char*>(data), size), "fuzz");
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
