// Seed derivation shared by the trial service and the haptic console: one SplitMix64 mix
// and the numbers of the streams a trial's seed is split into. A live trial's console and a
// lockstep run of the same trial derive the same seeds from here, so they simulate the same
// participant noise and water current. Header-only, pure, thread-safe.
#pragma once

#include <cstdint>

namespace cohelm::seeds {

/// The SplitMix64 increment (2^64 / golden ratio).
inline constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ULL;

/// The SplitMix64 finaliser of a + kGolden * (b + 1): a 64-bit mix of two values.
constexpr std::uint64_t mix_seed(std::uint64_t a, std::uint64_t b) {
  std::uint64_t z = a + kGolden * (b + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// Streams of a trial seed T: mix_seed(T, stream).
inline constexpr std::uint64_t kOperatorNoiseStream = 11;  ///< the simulated participant's noise
inline constexpr std::uint64_t kCurrentStream = 12;        ///< the water current

}  // namespace cohelm::seeds
