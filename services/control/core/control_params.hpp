// Parameters of the control core. Plain value type, thread-compatible. Every field
// states its default, its accepted range and its unit; the ranges are enforced where they
// are declared, by the control service's describe() (services/control/control_config.cpp),
// and check_params() enforces only the rules between fields.
#pragma once

#include "common/config/key_error.hpp"
#include "services/control/core/control_types.hpp"

namespace cohelm::control {

struct ControlParams {
  // --- path-following law (README "The law") ---
  /// K2: weight of e2^2 in V0 = K2 e2^2/2 + K3 e3^2/2. Default 1, range (0, 100], 1/m^2.
  double k2_1_m2{1.0};
  /// K3: weight of e3^2 in V0. Default 1, range (0, 100], 1/rad^2.
  double k3_1_rad2{1.0};
  /// c0 > 0 of the Sontag-type gain p = c0 + (a + sqrt(a^2 + b^4)) / b^2. Sets the
  /// heading gain near the path (u ~ c0 K3 e3). Default 1, range (0, 100], 1/s.
  double c0_1_s{1.0};
  /// alpha of beta = sgn(V) atan(alpha e2): how steeply the translation turns toward
  /// the path. Default 6 (e2 decays with time constant 1/(alpha V) = 0.8 s at 0.2 m/s;
  /// 3 left the curves to the operator for too long in the simulated study), range (0, 50], 1/m.
  double alpha_1_m{6.0};
  /// |beta| limit. Default 0.8 (46 deg), range (0, 1.5], rad.
  double beta_max_rad{0.8};
  /// Adds the yaw rate that keeps e3 constant on a curve (u_ff = rho V cos beta /
  /// (cos e3 + rho e2)) and applies the Sontag formula to the remaining drift. Without
  /// it the law chatters on arcs (README). Default true.
  bool curvature_feedforward{true};
  /// The feedforward fades out (quintic) over this last part of the e3 range of D,
  /// ending at |e3| = pi/2 - e3_margin_rad, where it would turn the vehicle away from
  /// the path heading. Default 0.3, range [0.01, (pi/2 - e3_margin_rad) / 2], rad.
  double feedforward_fade_rad{0.3};
  /// The law is evaluated with |e3| clamped to pi/2 - e3_margin_rad (domain D).
  /// Default 0.1, range [0.01, 1.0], rad.
  double e3_margin_rad{0.1};
  /// The law is evaluated with e2 clamped so that 1 + rho e2 / cos e3 >= this (domain D,
  /// away from the centre of curvature). Default 0.2, range [0.01, 0.9], 1.
  double curvature_margin{0.2};

  // --- limits ---
  /// |v_xi|, |v_eta| limit; the translation is scaled keeping its direction.
  /// Default 0.35, range (0, 2], m/s.
  double v_max_m_s{0.35};
  /// |omega| and |u| limit, also h's saturation value. Default 0.5, range (0, 3], rad/s.
  double omega_max_rad_s{0.5};

  // --- stick map omega_d = h(phi_y) (README "Stick map") ---
  /// Lateral stick angle at which h reaches omega_max. Default 0.35, range (0, 1.5], rad.
  double phi_max_rad{0.35};
  /// |phi_y| below this gives h = 0. Default 0.02, range [0, 0.5 phi_max], rad.
  double phi_deadband_rad{0.02};
  /// Fraction of the live travel rounded (quadratically) at each end of h; h is linear
  /// in between. Default 0.2, range [0.01, 0.5], 1.
  double stick_rounding{0.2};
  /// |u| below this maps to a stick target on a straight ramp from 0 to h^-1(bridge)
  /// (continuous phi_d across u = 0, bounded dead zone |h(h^-1(u)) - u| < bridge).
  /// 0 gives the exact inverse, whose target jumps by 2 phi_deadband at u = 0.
  /// Default 0.005, range [0, 0.1 omega_max], rad/s.
  double guidance_bridge_rad_s{0.005};

  // --- haptic guidance gains sent to the console (scaled by the blend weight) ---
  /// Stiffness toward phi_d. Default 4, range [0, 100], N/rad.
  double guidance_kp_n_rad{4.0};
  /// Damping of the stick rate. Default 0.1, range [0, 10], N s/rad.
  double guidance_kd_n_s_rad{0.1};

  // --- freshness ---
  /// Operator input older than this: dead man (zero command). Default 0.2, range (0, 5], s.
  double operator_timeout_s{0.2};
  /// Path observation older than this: assistance off. Default 0.3, range (0, 5], s.
  double path_timeout_s{0.3};
  /// Vehicle state older than this: assistance off. Default 0.5, range (0, 10], s.
  double vehicle_timeout_s{0.5};
  /// A sample stamped further than this in the future counts as stale (a wrong clock
  /// must not keep the dead man from firing). Default 0.05, range [0, 1], s.
  double future_tolerance_s{0.05};

  // --- hand-over (README "Hand-over") ---
  /// Assistance weight 0 -> 1 over this time after (re-)engaging, quintic profile.
  /// Default 1.0, range [0, 10], s; 0 switches at once.
  double blend_time_s{1.0};
  /// Assistance weight 1 -> 0 over this time when it turns off. Default 0.3,
  /// range [0, 5], s; 0 switches at once.
  double fade_out_s{0.3};
  /// Longest time step the blend advances by in one cycle (a stalled node must not
  /// skip the ramp). Default 0.1, range (0, 1], s.
  double dt_max_s{0.1};

  // --- input validation ranges (a sample outside is rejected) ---
  /// |OperatorInput.speed_m_s| accepted. Default 1.0, range (0, 5], m/s.
  double speed_input_max_m_s{1.0};
  /// |PathObservation.e2_m| accepted when valid. Default 2.0, range (0, 20], m.
  double e2_input_max_m{2.0};
  /// |PathObservation.rho_1_m| accepted when valid. Default 10, range (0, 100], 1/m.
  double rho_input_max_1_m{10.0};
  /// |OperatorInput.phi_y_rad| accepted. Default 1.5, range [phi_max, 3.2], rad.
  double phi_input_max_rad{1.5};

  // --- issue 15: water current estimate and compensation, README "Water current" ---
  /// k_d of the body-fixed lateral drift estimate d' = -k_d e2 (what the vehicle's own
  /// sway tracking leaves), commanded as v_eta -= d; 0 = off. Default 0.3, range [0, 5],
  /// 1/s^2.
  double drift_gain_1_s2{0.3};
  /// k_w of the world-fixed water current estimate w' = (k_w / K2) R(theta) phi(e2, e3,
  /// rho) (both components), commanded as v -= R(theta)^T w; 0 = off. On a line d and w
  /// add up: e2 sees k_d + k_w. Both 0: the paper's law. Default 0.3 (tuned for the
  /// head-on current in the sim), range [0, 5], 1/s^2.
  double current_gain_1_s2{0.3};
  /// |d| and |w| are clamped to this. Default 0.2, range [0, 1], m/s.
  double drift_max_m_s{0.2};
  /// d and w adapt only while |V| is at least this (it is not observable when hovering).
  /// Default 0.05, range [0, 1], m/s.
  double drift_min_speed_m_s{0.05};
  /// kappa: weight of the e3 rho term of the along-track regressor (1: the full gradient
  /// of V1; smaller is less sensitive to the yaw lag at curve entries, which the
  /// kinematics do not model). Default 0.25, range [0, 1], 1.
  double drift_along_gain{0.25};
  /// In CC, the compensation stays applied this long while the path is invalid or stale
  /// (a gap: the water does not change with the tape), then fades out. Default 10,
  /// range [0, 120], s.
  double drift_hold_s{10.0};
  /// After the vehicle was lost (vehicle/state stale: a failsafe, a cut tether; the
  /// vehicle coasts) and is back, d and w do not adapt for this long: the displacement the
  /// path follower then recovers from is not the water's doing (adapted on, it was learned
  /// as a current and held through the next gap). Default 3, range [0, 60], s.
  double drift_resume_s{3.0};

  /// Mode after start. Default MC (the operator opts into the assistance).
  Mode initial_mode{Mode::kMc};
};

/// Checks the rules between fields that no single key's range states (the dead band at
/// most half the travel, the bridge at most a tenth of omega_max, the accepted stick angle
/// at least the travel, the feedforward's fade within its share of D). Throws
/// config::KeyError naming the config key of the first rule broken (also for NaN).
void check_params(const ControlParams& p);

}  // namespace cohelm::control
