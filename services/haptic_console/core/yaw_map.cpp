#include "services/haptic_console/core/yaw_map.hpp"

#include <algorithm>
#include <cmath>

#include "services/haptic_console/core/param_check.hpp"

namespace cohelm::haptic_console {

namespace {

double shape(double x, double r) {
  if (r <= 0.0) return x;
  const double m = 1.0 / (1.0 - r);
  if (x <= r) return m * x * x / (2.0 * r);
  if (x <= 1.0 - r) return m * (x - 0.5 * r);
  return 1.0 - m * (1.0 - x) * (1.0 - x) / (2.0 * r);
}

// The three pieces of shape() meet at y = m r / 2 and y = 1 - m r / 2.
double shape_inverse(double y, double r) {
  if (r <= 0.0) return y;
  const double m = 1.0 / (1.0 - r);
  const double knee = 0.5 * m * r;
  if (y <= knee) return std::sqrt(2.0 * r * y / m);
  if (y <= 1.0 - knee) return y / m + 0.5 * r;
  return 1.0 - std::sqrt(2.0 * r * (1.0 - y) / m);
}

}  // namespace

YawMap::YawMap(const YawMapParams& p) : p_(p) {
  constexpr const char* kWhere = "yaw map";
  require(p.omega_max_rad_s > 0.0 && p.omega_max_rad_s <= 3.0, kWhere, "omega_max_rad_s must be in (0, 3]");
  require(p.phi_max_rad > 0.0 && p.phi_max_rad <= 1.0, kWhere, "phi_max_rad must be in (0, 1]");
  require(p.phi_deadband_rad >= 0.0 && p.phi_deadband_rad < 0.5 * p.phi_max_rad, kWhere,
          "phi_deadband_rad must be in [0, phi_max_rad / 2)");
  require(in_range(p.rounding_frac, 0.0, 0.5), kWhere, "rounding_frac must be in [0, 0.5]");
}

double YawMap::omega(double phi_rad) const {
  if (!std::isfinite(phi_rad)) return 0.0;
  const double d = p_.phi_deadband_rad;
  const double x = std::clamp((std::abs(phi_rad) - d) / (p_.phi_max_rad - d), 0.0, 1.0);
  return std::copysign(p_.omega_max_rad_s * shape(x, p_.rounding_frac), phi_rad);
}

double YawMap::phi(double omega_rad_s) const {
  if (!std::isfinite(omega_rad_s) || omega_rad_s == 0.0) return 0.0;
  const double y = std::min(std::abs(omega_rad_s) / p_.omega_max_rad_s, 1.0);
  const double d = p_.phi_deadband_rad;
  return std::copysign(d + shape_inverse(y, p_.rounding_frac) * (p_.phi_max_rad - d), omega_rad_s);
}

}  // namespace cohelm::haptic_console
