#include "services/haptic_console/core/yaw_map.hpp"

#include <cmath>

#include "common/stickmap/stick_map.hpp"
#include "services/haptic_console/core/param_check.hpp"

namespace cohelm::haptic_console {

namespace {

stickmap::StickShape shape_of(const YawMapParams& p) {
  return {p.omega_max_rad_s, p.phi_max_rad, p.phi_deadband_rad, p.rounding_frac};
}

}  // namespace

YawMap::YawMap(const YawMapParams& p) : p_(p) {
  constexpr const char* kWhere = "stick_map";
  require_key(p.omega_max_rad_s > 0.0 && p.omega_max_rad_s <= 3.0, kWhere, "omega_max_rad_s",
              "must be in (0, 3]");
  require_key(p.phi_max_rad > 0.0 && p.phi_max_rad <= 1.0, kWhere, "phi_max_rad", "must be in (0, 1]");
  require_key(p.phi_deadband_rad >= 0.0 && p.phi_deadband_rad < 0.5 * p.phi_max_rad, kWhere,
              "phi_deadband_rad", "must be in [0, phi_max_rad / 2)");
  require_key(in_range(p.rounding_frac, 0.0, 0.5), kWhere, "rounding", "must be in [0, 0.5]");
}

double YawMap::omega(double phi_rad) const {
  return std::isfinite(phi_rad) ? stickmap::yaw_rate(phi_rad, shape_of(p_)) : 0.0;
}

double YawMap::phi(double omega_rad_s) const {
  return std::isfinite(omega_rad_s) ? stickmap::stick_angle(omega_rad_s, shape_of(p_)) : 0.0;
}

}  // namespace cohelm::haptic_console
