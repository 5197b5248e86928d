#include "tests/support/dependency.h"

#include <cstdlib>
#include <string_view>

namespace conav::testing {

bool in_ci() {
  const char* ci = std::getenv("CI");
  if (ci == nullptr) return false;
  const std::string_view v(ci);
  return v == "true" || v == "1";
}

}  // namespace conav::testing
