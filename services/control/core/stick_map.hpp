// The lateral stick map omega_d = h(phi_y) and the guidance target phi_d = h^-1(u)
// (paper section II-C). Pure functions of ControlParams; thread-safe.
//
// Shape (README "Stick map"): zero in the dead band |phi| <= phi_deadband, then over the
// live travel x = (|phi| - phi_deadband) / (phi_max - phi_deadband) in [0, 1] a C1 curve
// s(x): quadratic on [0, r], linear on [r, 1 - r], quadratic on [1 - r, 1] with slope 0
// at both ends (r = stick_rounding), h = sgn(phi) omega_max s(x); h = +-omega_max beyond
// phi_max. h is odd, C1, non-decreasing, and strictly increasing on the live travel.
#pragma once

#include "services/control/core/control_params.hpp"

namespace cohelm::control {

/// h: stick angle (rad) -> yaw rate (rad/s), in [-omega_max, omega_max].
double stick_to_yaw_rate(double phi_rad, const ControlParams& p);

/// The exact inverse of h on the live travel: for 0 < |u| < omega_max it returns the
/// unique phi with h(phi) = u (|phi| in (phi_deadband, phi_max)); 0 for u = 0;
/// +-phi_max for |u| >= omega_max. Discontinuous at u = 0 when phi_deadband > 0.
double yaw_rate_to_stick_exact(double u_rad_s, const ControlParams& p);

/// The guidance target phi_d: the exact inverse for |u| >= guidance_bridge_rad_s, and
/// below it the straight ramp from 0 to yaw_rate_to_stick_exact(+-bridge), so that
/// phi_d is continuous in u. Round trip: |h(phi_d(u)) - u| <= guidance_bridge_rad_s.
double yaw_rate_to_stick(double u_rad_s, const ControlParams& p);

}  // namespace cohelm::control
