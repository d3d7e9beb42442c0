#include "common/stickmap/stick_map.hpp"

#include <algorithm>
#include <cmath>

namespace cohelm::stickmap {
namespace {

// s(x): its derivative is a trapezoid rising over [0, r], flat at m, falling over [1 - r, 1].
double shape(double x, double r) {
  if (r <= 0.0) return x;
  const double m = 1.0 / (1.0 - r);
  if (x <= r) return m * x * x / (2.0 * r);
  if (x <= 1.0 - r) return m * (x - 0.5 * r);
  const double t = 1.0 - x;
  return 1.0 - m * t * t / (2.0 * r);
}

// The three pieces meet at y = m r / 2 and y = 1 - m r / 2.
double shape_inverse(double y, double r) {
  if (r <= 0.0) return y;
  const double m = 1.0 / (1.0 - r);
  const double knee = 0.5 * m * r;
  if (y <= knee) return std::sqrt(2.0 * r * y / m);
  if (y <= 1.0 - knee) return y / m + 0.5 * r;
  return 1.0 - std::sqrt(2.0 * r * (1.0 - y) / m);
}

}  // namespace

double yaw_rate(double phi_rad, const StickShape& s) {
  const double live = s.phi_max_rad - s.phi_deadband_rad;
  const double x = std::clamp((std::abs(phi_rad) - s.phi_deadband_rad) / live, 0.0, 1.0);
  return std::copysign(s.omega_max_rad_s * shape(x, s.rounding), phi_rad);
}

double stick_angle(double u_rad_s, const StickShape& s) {
  if (u_rad_s == 0.0) return 0.0;
  const double y = std::min(std::abs(u_rad_s) / s.omega_max_rad_s, 1.0);
  const double live = s.phi_max_rad - s.phi_deadband_rad;
  return std::copysign(s.phi_deadband_rad + live * shape_inverse(y, s.rounding), u_rad_s);
}

}  // namespace cohelm::stickmap
