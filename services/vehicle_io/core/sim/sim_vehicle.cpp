#include "services/vehicle_io/core/sim/sim_vehicle.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cohelm::vehicle_io::sim {

namespace {

const SimVehicleParams& checked(const SimVehicleParams& p) {
  if (!(p.integration_rate_hz >= 200.0 && p.integration_rate_hz <= 10000.0)) {
    throw std::invalid_argument("integration_rate_hz must be in [200, 10000]");
  }
  return p;
}

}  // namespace

SimVehicle::SimVehicle(const SimVehicleParams& params, const geometry::Pose2& start)
    : params_(checked(params)),
      model_(params.hydro, {start, {}}),
      allocator_(params.thrusters),
      bank_(params.thrusters),
      controller_(params.hydro, params.controller),
      current_(params.current),
      estimator_(params.velocity_sensor, params.hydro, {}) {}

void SimVehicle::set_armed(bool armed) {
  const bool was = thrust_enabled();
  armed_ = armed;
  if (was && !thrust_enabled()) controller_.reset();
}

void SimVehicle::set_failsafe(bool failsafe) {
  const bool was = thrust_enabled();
  failsafe_ = failsafe;
  if (was && !thrust_enabled()) controller_.reset();
}

void SimVehicle::step(double dt_s) {
  if (!std::isfinite(dt_s) || dt_s <= 0.0) return;
  // The small slack keeps dt = k / rate from rounding up to k + 1 steps.
  const double n_real = std::ceil(dt_s * params_.integration_rate_hz - 1e-9);
  const auto n = static_cast<long>(std::max(n_real, 1.0));
  const double h = dt_s / static_cast<double>(n);
  for (long i = 0; i < n; ++i) substep(h);
}

void SimVehicle::substep(double h) {
  if (thrust_enabled()) {
    const Tau desired = controller_.update(setpoint_, estimator_.estimate(), h);
    allocation_ = allocator_.allocate(desired);
    controller_.set_achieved(allocation_.achieved);
  } else {
    allocation_ = Allocation{};
  }
  bank_.step(allocation_.thrust_n, h);
  const BodyVelocity before = model_.state().nu;
  const Tau thrust = allocator_.force(bank_.thrust());
  model_.step(h, thrust, current_.velocity());
  estimator_.step(h, before, model_.state().nu, thrust);
  current_.step(h);
  time_s_ += h;
}

}  // namespace cohelm::vehicle_io::sim
