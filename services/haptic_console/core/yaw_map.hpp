// The lateral stick map omega_d = h(phi_y) (paper eq. 16) and its inverse phi_d = h^-1(u).
// The console, the simulated operator and control must use the same parameters; the node
// reads them from the one shared config. Value type, immutable, thread-safe.
#pragma once

namespace cohelm::haptic_console {

struct YawMapParams {
  /// Yaw rate at full stick travel (control's omega_max_rad_s); default 0.5, range (0, 3], rad/s.
  double omega_max_rad_s{0.5};
  /// Full stick travel (also the mechanical stop); default 0.35, range (0, 1], rad.
  double phi_max_rad{0.35};
  /// Dead band around the centre in which h = 0; default 0.02, range [0, phi_max/2), rad.
  double phi_deadband_rad{0.02};
  /// Fraction of the live travel rounded quadratically at EACH end (control's
  /// stick_rounding), so h is C1 at the dead band's edge and at full travel; default 0.2,
  /// range [0, 0.5], 1 (0: linear, with kinks).
  double rounding_frac{0.2};
};

/// Shape, the same as control's stick map: with x = (|phi| - d) / (phi_max - d) in [0, 1],
/// r = rounding_frac and m = 1 / (1 - r) (so that s(1) = 1),
///   s(x) = m x^2 / (2 r)          on [0, r]
///          m (x - r / 2)          on [r, 1 - r]
///          1 - m (1 - x)^2 / (2 r) on [1 - r, 1],
///   h(phi) = sign(phi) omega_max s(x).
/// Strictly increasing on the live travel, so every |u| in (0, omega_max) has exactly one
/// stick angle; h^-1(0) = 0 and a tiny u maps to just outside the dead band (the exact
/// inverse: a jump of +-d when u changes sign, which the operator's neuromuscular lag and
/// the console's guidance filter smooth; control bridges it for phi_d).
class YawMap {
 public:
  /// Throws std::invalid_argument when a parameter is out of its range.
  explicit YawMap(const YawMapParams& p = {});

  /// h(phi): yaw rate for a stick angle (clamped to the travel), rad/s. Non-finite -> 0.
  double omega(double phi_rad) const;
  /// h^-1(omega): stick angle for a yaw rate (clamped to +-omega_max), rad. Non-finite -> 0.
  double phi(double omega_rad_s) const;

  const YawMapParams& params() const { return p_; }

 private:
  YawMapParams p_;
};

}  // namespace cohelm::haptic_console
