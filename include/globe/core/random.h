// splitmix64: the small, fast, seedable generator behind globe's deterministic sampling (area-
// uniform samples in globe compare, the orientation search's start rotations). The same seed
// gives the same stream on every platform and thread count.
#pragma once

#include <cstdint>

namespace globe {

/// splitmix64 (Steele, Lea, Flood 2014). `state` is the seed; every call advances it.
struct SplitMix {
  std::uint64_t state;
  /// The next 64 random bits.
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
};

}  // namespace globe
