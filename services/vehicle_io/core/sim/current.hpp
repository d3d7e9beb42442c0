// Water current in the world frame: a constant mean plus an optional first-order
// Gauss-Markov (Ornstein-Uhlenbeck) variation per axis, driven by a seeded generator so
// that a run is reproducible for a seed. The normal deviates are made here from
// std::mt19937_64, whose sequence the standard fixes, rather than by
// std::normal_distribution, whose algorithm differs between standard libraries.
// Value type, thread-compatible.
#pragma once

#include <cstdint>

#include "common/geometry/se2.hpp"
#include "services/vehicle_io/core/sim/normal_rng.hpp"

namespace cohelm::vehicle_io::sim {

struct CurrentParams {
  double mean_x_m_s{0.0};  ///< mean world-x current, default 0, [-1, 1], m/s
  double mean_y_m_s{0.0};  ///< mean world-y current, default 0, [-1, 1], m/s
  double sigma_m_s{0.0};   ///< stationary std dev per axis, default 0 (constant current), [0, 0.5], m/s
  double correlation_time_s{30.0};  ///< Gauss-Markov time constant, default 30, [0.1, 3600], s
  std::uint64_t seed{1};            ///< generator seed, default 1, any
};

class WaterCurrent {
 public:
  /// Starts at the mean (no transient), so a run with sigma_m_s = 0 is a constant current.
  explicit WaterCurrent(const CurrentParams& params = {});

  /// Advances by dt_s (> 0) with the exact discretisation of the Gauss-Markov process,
  /// so the statistics do not depend on the step.
  void step(double dt_s);

  /// Current velocity in the world frame, m/s.
  geometry::Vec2 velocity() const { return velocity_; }
  const CurrentParams& params() const { return params_; }

 private:
  CurrentParams params_;
  NormalRng rng_;
  geometry::Vec2 velocity_;
};

}  // namespace cohelm::vehicle_io::sim
