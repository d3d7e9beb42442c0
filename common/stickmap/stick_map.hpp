// The lateral stick map of the paper (section II-C): omega_d = h(phi_y), and its inverse.
// One implementation for control (the command and the guidance target phi_d = h^-1(u)) and
// the haptic console (the simulated operator's intent, the display), so both always use
// the same h. Pure functions; thread-safe.
//
// Shape: zero in the dead band |phi| <= d; over the live travel x = (|phi| - d) /
// (phi_max - d) in [0, 1] a C1 curve s(x) with r = rounding and m = 1 / (1 - r):
//   s(x) = m x^2 / (2 r)           on [0, r]
//          m (x - r / 2)           on [r, 1 - r]
//          1 - m (1 - x)^2 / (2 r) on [1 - r, 1]     (r = 0: s(x) = x)
//   h(phi) = sign(phi) omega_max s(x), and +-omega_max beyond phi_max.
// h is odd, non-decreasing and strictly increasing on the live travel.
#pragma once

namespace cohelm::stickmap {

struct StickShape {
  double omega_max_rad_s{0.5};    ///< yaw rate at full travel, > 0, rad/s
  double phi_max_rad{0.35};       ///< full travel, > 0, rad
  double phi_deadband_rad{0.02};  ///< dead band, [0, phi_max / 2), rad
  double rounding{0.2};           ///< fraction of the live travel rounded at each end, [0, 0.5], 1
  bool operator==(const StickShape&) const = default;
};

/// h(phi): yaw rate for a stick angle, in [-omega_max, omega_max], rad/s.
double yaw_rate(double phi_rad, const StickShape& s);
/// The exact inverse on the live travel: for 0 < |u| < omega_max the unique phi with
/// h(phi) = u (|phi| in (d, phi_max)); 0 for u = 0; +-phi_max for |u| >= omega_max.
double stick_angle(double u_rad_s, const StickShape& s);

}  // namespace cohelm::stickmap
