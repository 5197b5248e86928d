#pragma once

namespace conav::testing {

/// Counts heap allocations (every operator new, on any thread) between start and stop, to
/// check that a hot path makes none. Linking a test that calls these replaces the global
/// operator new of its executable with a counting one.
void start_counting_allocations();
/// The allocations since start_counting_allocations().
long stop_counting_allocations();

}  // namespace conav::testing
