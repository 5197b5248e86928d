#include "tests/support/allocation_counter.h"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

// ThreadSanitizer's runtime defines operator new itself (strongly, where AddressSanitizer's
// gives way): under it there is no counting, and tests/sanitize.sh leaves the counting test out.
#if defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define CONAV_NO_ALLOCATION_COUNTER 1
#endif
#endif

#ifndef CONAV_NO_ALLOCATION_COUNTER
// In the same object file as the functions below, so every test that counts gets them.
void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif

namespace conav::testing {

void start_counting_allocations() {
  g_allocations = 0;
  g_counting = true;
}

long stop_counting_allocations() {
  g_counting = false;
  return g_allocations.load();
}

}  // namespace conav::testing
