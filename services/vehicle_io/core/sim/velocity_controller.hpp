// The onboard body-velocity controller tracking [v_xi, v_eta, omega] setpoints, as the
// paper's robot had (its guidance law treats the body velocities as the plant input):
// model feed-forward plus PI feedback with anti-windup, per axis,
//
//   nu_ref' = (nu_d - nu_ref) / reference_time_s          (reference model, exact step)
//   tau     = M nu_ref' + D(nu_ref) nu_ref [+ C(nu_ref) nu_ref] + M (kp e + ki int e),
//   e       = lag(nu_ref) - nu,
//
// with M the diagonal of the controller's inertia model, so kp is a bandwidth in 1/s and
// ki is in 1/s^2 whatever the vehicle's mass. The reference model turns a setpoint step
// into a reachable trajectory whose force the feed-forward supplies; the PI then only
// corrects model error, current and thruster lag, so the integrator is not charged by the
// step and does not cause overshoot.
//
// Anti-windup by conditional integration: while the allocator could not deliver an axis's
// demand (set_achieved) the integrator of that axis does not integrate errors that would
// push further into the saturation; its magnitude is also clamped.
//
// Measured on the default vehicle (Wu 2018 hull, default thrusters incl. their 0.08 s lag,
// 500 Hz; tests/unit/vehicle_io_sim checks these bounds): steps from rest of 0.2-0.5 m/s in
// surge or sway and 0.2-1.0 rad/s in yaw rise 10-90 % in 0.29-0.30 s with overshoot below
// 1 % when the model is exact (a 1 m/s sway step saturates the thrusters: 0.31 s, 3 %).
// With the controller's inertia and damping off by a factor 0.7-2 the rise time is
// 0.15-0.37 s and the overshoot at most 4.3 % (7.8 % at factor 0.5); the error 2 s after
// the step is below 0.5 % and the integrator removes it entirely.
//
// Pure; a value type, thread-compatible.
#pragma once

#include "services/vehicle_io/core/sim/hydrodynamics.hpp"
#include "services/vehicle_io/core/sim/types.hpp"

namespace cohelm::vehicle_io::sim {

struct VelocityControllerParams {
  double reference_time_s{
      0.1};  ///< reference-model time constant, 0 = steps pass unfiltered, default 0.1, [0, 2], s
  double actuator_time_s{
      0.08};  ///< thruster lag the feedback expects, 0 = none, default 0.08 (ThrusterParams), [0, 1], s
  double kp_u_1_s{8.0};    ///< surge proportional gain, default 8, [0, 50], 1/s
  double ki_u_1_s2{16.0};  ///< surge integral gain, default 16, [0, 200], 1/s^2
  double kp_v_1_s{8.0};    ///< sway proportional gain, default 8, [0, 50], 1/s
  double ki_v_1_s2{16.0};  ///< sway integral gain, default 16, [0, 200], 1/s^2
  double kp_r_1_s{8.0};    ///< yaw-rate proportional gain, default 8, [0, 50], 1/s
  double ki_r_1_s2{
      30.0};  ///< yaw-rate integral gain (yaw damping is large for its inertia), default 30, [0, 200], 1/s^2
  double integral_max_x_n{40.0};  ///< clamp of the surge integral force, default 40, [0, 200], N
  double integral_max_y_n{40.0};  ///< clamp of the sway integral force, default 40, [0, 200], N
  double integral_max_n_nm{4.0};  ///< clamp of the yaw integral moment, default 4, [0, 50], N m
  bool coriolis_feedforward{
      true};  ///< add C(nu_ref) nu_ref so turning at speed does not slip sideways, default true
};

class VelocityController {
 public:
  /// model: the controller's idea of the vehicle (need not equal the simulated one).
  explicit VelocityController(const HydroParams& model = {}, const VelocityControllerParams& params = {});

  /// The generalized force to ask of the allocator for setpoint sp at measured velocity nu
  /// (over ground, body frame), advancing the reference and the integrator by dt_s (>= 0).
  /// The first call after construction or reset() starts the reference at nu (bumpless).
  /// A non-finite input resets the controller and returns zero.
  Tau update(const BodyVelocity& sp, const BodyVelocity& nu, double dt_s);

  /// What the allocator achieved of the last update()'s output; feeds the anti-windup at
  /// the next update(). Not calling it means "no saturation".
  void set_achieved(const Tau& achieved) { last_achieved_ = achieved; }

  /// Clears the integrator, the saturation memory and the reference (after disarming).
  void reset();

  /// The integral part of the output, M ki int e, [N, N, N m].
  Tau integral_force() const { return integral_; }
  /// The reference velocity being tracked.
  const BodyVelocity& reference() const { return ref_; }
  const VelocityControllerParams& params() const { return params_; }

 private:
  HydroParams model_;
  VelocityControllerParams params_;
  Tau inertia_;
  BodyVelocity ref_{};
  BodyVelocity expected_{};  ///< ref_ through the expected actuator lag
  bool started_{false};
  Tau integral_{};  ///< M ki int e per axis, [N, N, N m]
  Tau last_command_{};
  Tau last_achieved_{};
};

}  // namespace cohelm::vehicle_io::sim
