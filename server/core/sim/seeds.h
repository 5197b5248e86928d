#pragma once

#include <cstdint>

namespace conav::sim {

/// SplitMix64 (Steele et al.): a well-mixed 64-bit value from (seed, index), so that trial i
/// of a study gets the same random stream whatever thread runs it.
inline std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (index + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace conav::sim
