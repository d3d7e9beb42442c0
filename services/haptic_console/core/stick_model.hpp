// The simulated device: the lateral axis of a motorised joystick.
//
// Units: the stick angle phi_y is in rad (> 0 = LEFT = counter-clockwise yaw request, as
// in OperatorInput.phi_y_rad); every force is a force at the GRIP, N, perpendicular to the
// shaft, so that the motor's limit and a hand's strength compare directly (a torque at
// the pivot is grip_lever_m times it). Stiffnesses are grip force per stick angle, N/rad,
// and dampings grip force per stick rate, N s/rad (the units of HapticGuidance.kp_n_rad).
//
// Dynamics:  J_tot phi'' = L (F_motor + F_hand - c phi' - F_c tanh(phi'/w_s) - k_s phi)
// with J_tot = J + the hand's inertia while it holds the grip; hard stops at +-phi_max
// (inelastic: the rate into the stop is removed). Integrated with semi-implicit Euler,
// the device's own viscous term implicitly so any c is stable.
//
// Value type; not thread-safe (one owner, the 1 kHz loop).
#pragma once

namespace cohelm::haptic_console {

struct StickParams {
  /// Inertia of grip, shaft and reflected motor rotor about the pivot; default 1.0e-3,
  /// range [1e-5, 0.1], kg m^2 (0.1 kg equivalent at a 0.1 m grip).
  double inertia_kg_m2{1.0e-3};
  /// Pivot to grip centre; default 0.1, range [0.02, 0.3], m.
  double grip_lever_m{0.1};
  /// Viscous friction; default 0.05, range [0, 2], N s/rad.
  double viscous_n_s_rad{0.05};
  /// Coulomb friction level; default 0.05, range [0, 1], N.
  double coulomb_n{0.05};
  /// Rate at which the Coulomb term reaches tanh(1) = 76 % of its level (smoothing, so the
  /// model has no stick-slip switching); default 0.05, range (0, 1], rad/s.
  double coulomb_smoothing_rad_s{0.05};
  /// Mechanical centring spring of the device; default 0.5, range [0, 20], N/rad.
  double spring_n_rad{0.5};
  /// Travel to the hard stops (keep equal to YawMapParams::phi_max_rad); default 0.35,
  /// range (0, 1], rad.
  double phi_max_rad{0.35};
};

struct StickState {
  double phi_rad{0.0};     ///< angle, > 0 left, rad
  double rate_rad_s{0.0};  ///< angular rate, rad/s
  int at_limit{0};         ///< +1 / -1 resting on the left / right stop, else 0
};

/// The forces acting on the grip during one step.
struct StickForces {
  double motor_n{0.0};             ///< haptic motor force at the grip, > 0 pushes left, N
  double hand_n{0.0};              ///< the hand's force at the grip, > 0 pushes left, N
  double hand_inertia_kg_m2{0.0};  ///< inertia the holding hand adds about the pivot, kg m^2
};

class StickModel {
 public:
  /// Throws std::invalid_argument when a parameter is out of its range.
  explicit StickModel(const StickParams& p = {});

  /// Advances by dt_s (> 0; larger steps are split into substeps of at most 1 ms so the
  /// integration stays stable). Non-finite forces count as 0. Returns the new state.
  const StickState& step(double dt_s, const StickForces& f);

  const StickState& state() const { return s_; }
  /// Puts the stick somewhere (tests, re-initialisation); the angle is clamped to the travel.
  void reset(const StickState& s);
  const StickParams& params() const { return p_; }

 private:
  void substep(double dt_s, const StickForces& f);

  StickParams p_;
  StickState s_;
};

}  // namespace cohelm::haptic_console
