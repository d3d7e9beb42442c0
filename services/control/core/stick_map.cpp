#include "services/control/core/stick_map.hpp"

#include <cmath>

#include "common/stickmap/stick_map.hpp"

namespace cohelm::control {
namespace {

stickmap::StickShape shape_of(const ControlParams& p) {
  return {p.omega_max_rad_s, p.phi_max_rad, p.phi_deadband_rad, p.stick_rounding};
}

}  // namespace

double stick_to_yaw_rate(double phi_rad, const ControlParams& p) {
  return stickmap::yaw_rate(phi_rad, shape_of(p));
}

double yaw_rate_to_stick_exact(double u_rad_s, const ControlParams& p) {
  return stickmap::stick_angle(u_rad_s, shape_of(p));
}

double yaw_rate_to_stick(double u_rad_s, const ControlParams& p) {
  const double bridge = p.guidance_bridge_rad_s;
  if (std::abs(u_rad_s) >= bridge) return yaw_rate_to_stick_exact(u_rad_s, p);
  // Inside the bridge the target slides linearly through the dead band instead of
  // jumping from -phi_deadband to +phi_deadband when u changes sign.
  return u_rad_s / bridge * yaw_rate_to_stick_exact(bridge, p);
}

}  // namespace cohelm::control
