#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

/// Always-on checks, in release builds too.
///
/// CONAV_THROW_UNLESS(cond, msg): bad caller input. Throws std::invalid_argument whose
///   message names the condition and `msg` (a stream expression, so it can carry values).
/// CONAV_INVARIANT(cond, why): a fact the code relies on; `why` says why it must hold.
///   Throws std::logic_error: reaching it is a bug in conav, not in the caller.

#define CONAV_THROW_UNLESS(cond, msg)                             \
  do {                                                            \
    if (!(cond)) {                                                \
      std::ostringstream conav_msg_;                              \
      conav_msg_ << msg; /* NOLINT(bugprone-macro-parentheses) */ \
      throw std::invalid_argument(conav_msg_.str());              \
    }                                                             \
  } while (false)

#define CONAV_INVARIANT(cond, why)                                                        \
  do {                                                                                    \
    if (!(cond)) {                                                                        \
      throw std::logic_error(std::string("conav invariant broken: " #cond " (") + (why) + \
                             ") at " __FILE__);                                           \
    }                                                                                     \
  } while (false)
