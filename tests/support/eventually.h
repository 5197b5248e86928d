#pragma once

#include <chrono>
#include <thread>

namespace conav::testing {

/// Polls `done` every 5 ms until it holds (true) or `limit` passes (false): waiting on another
/// thread or process (a socket's, DDS discovery and delivery), never timing anything.
template <class F>
bool eventually(F done, std::chrono::milliseconds limit = std::chrono::milliseconds(3000)) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace conav::testing
