// The cooperative path-following law (paper section II-B, corrected; derivation in
// services/control/README.md). Pure functions; thread-safe.
//
// Errors e = [e2, e3] to the reference point on the path where the vehicle's lateral
// axis crosses it (e1 = 0), signs of common/geometry/frames.hpp. With v_xi = V cos beta,
// v_eta = V sin beta and V_r from e1' = 0 (eq. 9) substituted exactly, the error
// dynamics are input-affine in u = omega:
//   e' = f(e) + g(e) u,
//   f = [ V (cos beta tan e3 - sin beta) ;  rho V cos beta / cos e3 ]   (m/s, rad/s)
//   g = [ -e2 tan e3 ;  -(1 + rho e2 / cos e3) ]                        (m/rad, 1)
// valid on D = { |e3| < pi/2, 1 + rho e2 / cos e3 > 0 }.
#pragma once

#include "common/geometry/se2.hpp"
#include "services/control/core/control_params.hpp"

namespace cohelm::control {

/// f and g of the input-affine error dynamics above, evaluated as given (caller keeps e
/// inside D).
struct ErrorDynamics {
  double f1_m_s{0.0};
  double f2_rad_s{0.0};
  double g1_m_rad{0.0};
  double g2{0.0};
};
ErrorDynamics error_dynamics(double e2_m, double e3_rad, double rho_1_m, double speed_m_s, double beta_rad);

/// beta = sgn(V) atan(alpha e2) clamped to +-beta_max (sgn(0) = 1): the translation
/// points toward the path whether the vehicle goes forward or reverses, rad.
double translation_direction(double e2_m, double speed_m_s, const ControlParams& p);

/// V_r = (V cos beta - e2 omega) / cos e3 (eq. 9), m/s. e3 is clamped into D as in the
/// law so that the value stays finite.
double reference_speed(double e2_m, double e3_rad, double speed_m_s, double beta_rad, double omega_rad_s,
                       const ControlParams& p);

/// The Sontag-type feedback -p b with p = c0 + (a + sqrt(a^2 + b^4)) / b^2 (p = c0 at
/// b = 0), evaluated without cancellation for a < 0. Gives a + b u = -c0 b^2 -
/// sqrt(a^2 + b^4). May return +-inf when b^2 underflows with a > 0 (the caller
/// saturates).
double sontag_feedback(double a, double b, double c0);

struct LawInput {
  double e2_m{0.0};
  double e3_rad{0.0};
  double rho_1_m{0.0};
  double speed_m_s{0.0};  ///< V, signed
};

struct LawOutput {
  double beta_rad{0.0};       ///< direction of translation, rad
  double u_rad_s{0.0};        ///< yaw rate, saturated to +-omega_max, rad/s
  double u_unsat_rad_s{0.0};  ///< before saturation (finite or +-inf), rad/s
  double u_ff_rad_s{0.0};     ///< curvature feedforward part (0 when disabled), rad/s
  double a{0.0};              ///< L_f V0 of the drift the Sontag formula sees, 1/s
  double b{0.0};              ///< L_g V0, 1/rad
  double v0{0.0};             ///< K2 e2^2/2 + K3 e3^2/2 of the input errors, 1
  double e2_law_m{0.0};       ///< e2 the law used (clamped into D), m
  double e3_law_rad{0.0};     ///< e3 the law used (clamped into D), rad
  bool fallback{false};       ///< the input errors were outside D (minus margins)
  bool saturated{false};      ///< |u_unsat| > omega_max
};

/// One evaluation of the law: u = u_ff + Sontag feedback on the drift f + g u_ff, with
/// u_ff = lambda rho V cos beta / (cos e3 + rho e2) (0 when curvature_feedforward is off;
/// lambda fades from 1 to 0 over the last feedforward_fade_rad of |e3| in D). Outside D (|e3| > pi/2 -
/// e3_margin, or 1 + rho e2/cos e3 < curvature_margin) the errors are clamped onto the margin of D, which
/// keeps u continuous and finite, of the sign that turns the heading toward the path's. Finite inputs give
/// finite outputs.
LawOutput path_following_law(const LawInput& in, const ControlParams& p);

/// issue 15: one step of the body-fixed lateral drift estimate, d' = -k_d e2 over dt
/// (clamped to +-drift_max; unchanged when |V| < drift_min_speed, |e2| > 0.15 m or k_d =
/// 0): what the vehicle's own sway tracking leaves (its hull model is not the water's).
/// The command's lateral velocity is V sin beta - d (README "Water current").
double drift_update(double d_m_s, double e2_m, double speed_m_s, double dt_s, const ControlParams& p);

/// issue 15: how a current error enters V0'. With the ground velocity V (cos beta,
/// sin beta) + w~ (w~ the part of the water current the command does not cancel, body
/// frame), V0' = a + b u + w~ . phi with
///   phi = ( K2 e2 tan e3 + kappa K3 e3 rho / cos e3 ,  -K2 e2 )   (xi, eta; 1/s per m/s)
/// for kappa = 1 (drift_along_gain; the default 0.25 damps what the vehicle's yaw lag at
/// curve entries puts into e3, README "Water current"). The xi part is the along-track
/// current: it changes V_r and so e2 (through tan e3) and e3 (through rho), which is why
/// it is observable on curves and at a heading error only.
geometry::Vec2 current_regressor(double e2_m, double e3_rad, double rho_1_m, const ControlParams& p);

/// issue 15: one step of the water current estimate w (world frame, m/s):
///   w' = (k_w / K2) R(yaw) phi(e2, e3, rho)
/// over dt (k_w = current_gain), its norm clamped to drift_max (README "Water current": V1 =
/// V0 + K2 |w~|^2 / (2 k_w) + K2 d~^2 / (2 k_d) then obeys V1' = a + b u whatever w). Unchanged when k_w = 0,
/// |V| < drift_min_speed, |e2| > 0.15 m, the errors are outside D (minus its margins) or dt <= 0. yaw_rad:
/// the vehicle's heading in any fixed frame (vehicle/state); the command subtracts R(yaw)^T w
/// (current_in_body).
geometry::Vec2 current_update(geometry::Vec2 w_m_s, const LawInput& in, double yaw_rad, double dt_s,
                              const ControlParams& p);

/// R(yaw)^T w: the estimated current in the body frame (xi, eta), m/s.
geometry::Vec2 current_in_body(geometry::Vec2 w_m_s, double yaw_rad);

/// K2 e2^2/2 + K3 e3^2/2.
double lyapunov_value(double e2_m, double e3_rad, const ControlParams& p);

}  // namespace cohelm::control
