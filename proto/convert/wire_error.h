#pragma once

#include <stdexcept>

namespace conav::convert {

/// A value off the wire that cannot be used (out of range, not finite, too many), with a
/// message that names the field and the value. The server answers it INVALID_ARGUMENT.
class WireError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace conav::convert
