#include "services/vehicle_io/core/sim/current.hpp"

#include <cmath>

#include "common/geometry/frames.hpp"

namespace cohelm::vehicle_io::sim {

WaterCurrent::WaterCurrent(const CurrentParams& params)
    : params_(params), rng_(params.seed), velocity_{params.mean_x_m_s, params.mean_y_m_s} {}

double WaterCurrent::normal() {
  // Box-Muller on 53-bit uniforms in (0, 1]; uses two draws per deviate, the second
  // deviate is discarded to keep the state machine trivial.
  constexpr double kScale = 1.0 / 9007199254740992.0;  // 2^-53
  const double u1 = (static_cast<double>(rng_() >> 11) + 1.0) * kScale;
  const double u2 = static_cast<double>(rng_() >> 11) * kScale;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * geometry::kPi * u2);
}

void WaterCurrent::step(double dt_s) {
  if (params_.sigma_m_s <= 0.0) return;
  const double phi = std::exp(-dt_s / params_.correlation_time_s);
  const double k = params_.sigma_m_s * std::sqrt(1.0 - phi * phi);
  velocity_.x = params_.mean_x_m_s + phi * (velocity_.x - params_.mean_x_m_s) + k * normal();
  velocity_.y = params_.mean_y_m_s + phi * (velocity_.y - params_.mean_y_m_s) + k * normal();
}

}  // namespace cohelm::vehicle_io::sim
