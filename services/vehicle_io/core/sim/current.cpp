#include "services/vehicle_io/core/sim/current.hpp"

#include <cmath>

namespace cohelm::vehicle_io::sim {

WaterCurrent::WaterCurrent(const CurrentParams& params)
    : params_(params), rng_(params.seed), velocity_{params.mean_x_m_s, params.mean_y_m_s} {}

void WaterCurrent::step(double dt_s) {
  if (params_.sigma_m_s <= 0.0) return;
  const double phi = std::exp(-dt_s / params_.correlation_time_s);
  const double k = params_.sigma_m_s * std::sqrt(1.0 - phi * phi);
  velocity_.x = params_.mean_x_m_s + phi * (velocity_.x - params_.mean_x_m_s) + k * rng_.normal();
  velocity_.y = params_.mean_y_m_s + phi * (velocity_.y - params_.mean_y_m_s) + k * rng_.normal();
}

}  // namespace cohelm::vehicle_io::sim
