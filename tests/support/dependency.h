#pragma once

#include <string>

#include <gtest/gtest.h>

namespace conav::testing {

/// True under CI (the environment's CI is "true" or "1"): there a test whose dependency is
/// missing fails, since a skip would leave the run green with nothing tested.
bool in_ci();

}  // namespace conav::testing

/// Ends the test when `available` is false: a failure in CI, a skip elsewhere (a developer's
/// machine without, say, PostgreSQL), saying in one line what is missing and how to get it.
#define CONAV_REQUIRE(available, what)                                                  \
  do {                                                                                  \
    if (!(available)) {                                                                 \
      if (::conav::testing::in_ci()) {                                                  \
        FAIL() << "missing in CI: " << what << " (deploy/install-deps.sh installs it)"; \
      } else {                                                                          \
        GTEST_SKIP() << "skipped: " << what << " missing here (CI fails instead; "      \
                     << "deploy/install-deps.sh installs it)";                          \
      }                                                                                 \
    }                                                                                   \
  } while (0)
