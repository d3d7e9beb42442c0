// Standard normal deviates from std::mt19937_64 (whose sequence the standard fixes) by
// Box-Muller, rather than std::normal_distribution (whose algorithm differs between
// standard libraries): a run is the same for a seed everywhere. Value type.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace cohelm::vehicle_io::sim {

class NormalRng {
 public:
  explicit NormalRng(std::uint64_t seed) : rng_(seed) {}
  /// One N(0, 1) deviate: two 53-bit uniforms in (0, 1]; the second deviate of the pair
  /// is discarded to keep the state machine trivial.
  double normal() {
    constexpr double kScale = 1.0 / 9007199254740992.0;  // 2^-53
    constexpr double kTwoPi = 6.283185307179586;
    const double u1 = (static_cast<double>(rng_() >> 11) + 1.0) * kScale;
    const double u2 = static_cast<double>(rng_() >> 11) * kScale;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
  }
  /// A uniform in [0, 1).
  double uniform() { return static_cast<double>(rng_() >> 11) * (1.0 / 9007199254740992.0); }

 private:
  std::mt19937_64 rng_;
};

}  // namespace cohelm::vehicle_io::sim
