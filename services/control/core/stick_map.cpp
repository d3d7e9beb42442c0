#include "services/control/core/stick_map.hpp"

#include <algorithm>
#include <cmath>

namespace cohelm::control {
namespace {

// s(x) on [0, 1]: its derivative is a trapezoid rising over [0, r], flat at m, falling
// over [1 - r, 1]; m = 1 / (1 - r) makes s(1) = 1.
double shape(double x, double r) {
  const double m = 1.0 / (1.0 - r);
  if (x <= r) return m * x * x / (2.0 * r);
  if (x <= 1.0 - r) return m * (x - 0.5 * r);
  const double t = 1.0 - x;
  return 1.0 - m * t * t / (2.0 * r);
}

double shape_inverse(double y, double r) {
  const double m = 1.0 / (1.0 - r);
  const double knee = 0.5 * m * r;  // s(r) = 1 - s(1 - r)
  if (y <= knee) return std::sqrt(2.0 * r * y / m);
  if (y <= 1.0 - knee) return y / m + 0.5 * r;
  return 1.0 - std::sqrt(2.0 * r * (1.0 - y) / m);
}

}  // namespace

double stick_to_yaw_rate(double phi_rad, const ControlParams& p) {
  const double live = p.phi_max_rad - p.phi_deadband_rad;
  const double x = std::clamp((std::abs(phi_rad) - p.phi_deadband_rad) / live, 0.0, 1.0);
  return std::copysign(p.omega_max_rad_s * shape(x, p.stick_rounding), phi_rad);
}

double yaw_rate_to_stick_exact(double u_rad_s, const ControlParams& p) {
  if (u_rad_s == 0.0) return 0.0;
  const double y = std::min(std::abs(u_rad_s) / p.omega_max_rad_s, 1.0);
  const double live = p.phi_max_rad - p.phi_deadband_rad;
  return std::copysign(p.phi_deadband_rad + live * shape_inverse(y, p.stick_rounding), u_rad_s);
}

double yaw_rate_to_stick(double u_rad_s, const ControlParams& p) {
  const double bridge = p.guidance_bridge_rad_s;
  if (std::abs(u_rad_s) >= bridge) return yaw_rate_to_stick_exact(u_rad_s, p);
  // Inside the bridge the target slides linearly through the dead band instead of
  // jumping from -phi_deadband to +phi_deadband when u changes sign.
  return u_rad_s / bridge * yaw_rate_to_stick_exact(bridge, p);
}

}  // namespace cohelm::control
