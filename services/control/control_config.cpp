#include "services/control/control_config.hpp"

#include "common/geometry/frames.hpp"
#include "common/stickmap/stick_map_config.hpp"

namespace cohelm::control {

void describe(config::Binder& b, Config& c) {
  b.num("control.rate_hz", c.rate_hz, 5.0, 500.0, "Hz",
        "floor rate of the control step: a step (and command, guidance, status) at least this often even "
        "without new input; the period must be at most half of timeouts.operator_timeout_s");
  b.num("control.max_rate_hz", c.max_rate_hz, 5.0, 2000.0, "Hz",
        "ceiling of the step and publication rate: a new path observation or operator input triggers a "
        "step at once unless the last one is less than 1/max_rate_hz ago; at least rate_hz (equal: purely "
        "periodic)");
  b.text("control.default_mode", c.default_mode,
         "mode after start; OperatorInput.mode_request switches it at run time", {"mc", "cc"});
  b.num("control.depth_setpoint_m", c.depth_setpoint_m, -1.0, 300.0, "m",
        "depth setpoint sent with every command, positive down; < 0 sends -1: hold the current depth");
  b.num("control.fault_log_quiet_s", c.fault_log_quiet_s, 0.05, 600.0, "s",
        "a rejected-input fault (topic, kind, field) is logged once per burst; a burst ends after this long "
        "without that fault (every dropped sample is counted in status.inputs_dropped)");

  // Each key's last part is the ControlParams field, so that the core README names the
  // same thing. Every key's range is declared here and only here; check_params() in the
  // core tests only the rules between keys (and names the key it rejects).
  ControlParams& p = c.law;
  b.positive("law.k2_1_m2", p.k2_1_m2, 100.0, "1/m^2", "K2, weight of e2^2 in V0 = K2 e2^2/2 + K3 e3^2/2");
  b.positive("law.k3_1_rad2", p.k3_1_rad2, 100.0, "1/rad^2", "K3, weight of e3^2 in V0");
  b.positive("law.c0_1_s", p.c0_1_s, 100.0, "1/s",
             "c0 of the Sontag-type gain p; heading gain near the path");
  b.positive("law.alpha_1_m", p.alpha_1_m, 50.0, "1/m",
             "alpha of beta = sgn(V) atan(alpha e2): how steeply the translation turns toward the path");
  b.positive("law.beta_max_rad", p.beta_max_rad, 1.5, "rad", "limit of |beta|");
  // issue 15: water current estimate and compensation
  b.num("law.drift_gain_1_s2", p.drift_gain_1_s2, 0.0, 5.0, "1/s^2",
        "k_d of the body-fixed lateral drift estimate d' = -k_d e2, commanded as v_eta -= d (0: off)");
  b.num("law.current_gain_1_s2", p.current_gain_1_s2, 0.0, 5.0, "1/s^2",
        "k_w of the world-fixed water current estimate w' = (k_w/K2) R(theta) phi(e2, e3, rho), both "
        "components, "
        "commanded as v -= R(theta)^T w (0: off; both 0: the paper's law)");
  b.num("law.drift_max_m_s", p.drift_max_m_s, 0.0, 1.0, "m/s", "clamp of |d| and of |w|");
  b.num("law.drift_min_speed_m_s", p.drift_min_speed_m_s, 0.0, 1.0, "m/s",
        "d and w adapt only while |V| is at least this (not observable when hovering)");
  b.num(
      "law.drift_along_gain", p.drift_along_gain, 0.0, 1.0, "1",
      "kappa: weight of the e3 rho term in the along-track part of the current estimate (1: full gradient)");
  b.num("law.drift_hold_s", p.drift_hold_s, 0.0, 120.0, "s",
        "CC: the current compensation stays applied this long while the path is invalid or stale (a gap), "
        "then fades out");
  b.num("law.drift_resume_s", p.drift_resume_s, 0.0, 60.0, "s",
        "after the vehicle was lost (vehicle/state stale) and is back, d and w do not adapt for this long "
        "(the recovery is not the water's doing)");
  b.flag("law.curvature_feedforward", p.curvature_feedforward,
         "add the yaw rate that keeps e3 constant on a curve (without it the law chatters on arcs)");
  b.num(
      "law.feedforward_fade_rad", p.feedforward_fade_rad, 0.01, 0.5 * (0.5 * geometry::kPi - 0.01), "rad",
      "the feedforward fades out over this last part of the e3 range of D; at most (pi/2 - e3_margin_rad)/2");
  b.num("law.e3_margin_rad", p.e3_margin_rad, 0.01, 1.0, "rad",
        "the law is evaluated with |e3| clamped to pi/2 - e3_margin_rad (domain D)");
  b.num("law.curvature_margin", p.curvature_margin, 0.01, 0.9, "1",
        "the law is evaluated with e2 clamped so that 1 + rho e2 / cos e3 >= this (domain D)");

  b.positive("limits.v_max_m_s", p.v_max_m_s, 2.0, "m/s",
             "limit of |v_xi| and |v_eta|; the translation is scaled keeping its direction");

  stickmap::describe(b, c.stick_map);

  b.num("guidance.guidance_bridge_rad_s", p.guidance_bridge_rad_s, 0.0, 0.3, "rad/s",
        "|u| below this maps to a straight ramp of stick targets (continuous phi_d at u = 0); at most "
        "omega_max_rad_s / 10; 0: exact inverse");
  b.num("guidance.guidance_kp_n_rad", p.guidance_kp_n_rad, 0.0, 100.0, "N/rad",
        "guidance stiffness toward phi_d, scaled by the blend weight");
  b.num("guidance.guidance_kd_n_s_rad", p.guidance_kd_n_s_rad, 0.0, 10.0, "N s/rad",
        "guidance damping of the stick rate, scaled by the blend weight");

  b.positive("timeouts.operator_timeout_s", p.operator_timeout_s, 5.0, "s",
             "operator input received longer ago than this: dead man, zero command");
  b.positive("timeouts.path_timeout_s", p.path_timeout_s, 5.0, "s",
             "path observation received longer ago than this: assistance off, reason PATH_STALE");
  b.positive("timeouts.vehicle_timeout_s", p.vehicle_timeout_s, 10.0, "s",
             "vehicle state received longer ago than this: assistance off, reason NO_VEHICLE");
  b.num("timeouts.future_tolerance_s", p.future_tolerance_s, 0.0, 1.0, "s",
        "a sample stamped further ahead than this counts as stale (the node stamps by receive time)");

  b.num("blend.blend_time_s", p.blend_time_s, 0.0, 10.0, "s",
        "assistance weight 0 -> 1 over this time after (re-)engaging; 0 switches at once");
  b.num("blend.fade_out_s", p.fade_out_s, 0.0, 5.0, "s",
        "assistance weight 1 -> 0 over this time when it turns off; 0 switches at once");
  b.positive("blend.dt_max_s", p.dt_max_s, 1.0, "s", "longest time step the blend advances by in one cycle");

  b.positive("inputs.speed_input_max_m_s", p.speed_input_max_m_s, 5.0, "m/s",
             "|OperatorInput.speed_m_s| accepted; larger is dropped");
  b.positive("inputs.e2_input_max_m", p.e2_input_max_m, 20.0, "m",
             "|PathObservation.e2_m| accepted on a valid observation");
  b.positive("inputs.rho_input_max_1_m", p.rho_input_max_1_m, 100.0, "1/m",
             "|PathObservation.rho_1_m| accepted on a valid observation");
  b.num("inputs.phi_input_max_rad", p.phi_input_max_rad, 0.0, 3.2, "rad",
        "|OperatorInput.phi_y_rad| accepted; at least phi_max_rad");

  dds::describe(b, c.qos);
  dds::topics::describe(b, c.topics);
}

ControlParams core_params(const Config& c) {
  ControlParams p = c.law;
  p.omega_max_rad_s = c.stick_map.omega_max_rad_s;
  p.phi_max_rad = c.stick_map.phi_max_rad;
  p.phi_deadband_rad = c.stick_map.phi_deadband_rad;
  p.stick_rounding = c.stick_map.rounding;
  p.initial_mode = c.default_mode == "cc" ? Mode::kCc : Mode::kMc;
  try {
    check_params(p);
  } catch (const config::KeyError& e) {
    throw config::ConfigError(e.key() + ": " + e.rule());
  }
  // The dead man can only act on cycle boundaries: at least two cycles per timeout.
  if (1.0 / c.rate_hz > 0.5 * p.operator_timeout_s) {
    throw config::ConfigError("control.rate_hz: " + std::to_string(c.rate_hz) +
                              " Hz is too slow for timeouts.operator_timeout_s = " +
                              std::to_string(p.operator_timeout_s) + " s (period at most half the timeout)");
  }
  if (c.max_rate_hz < c.rate_hz) {
    throw config::ConfigError("control.max_rate_hz: " + std::to_string(c.max_rate_hz) +
                              " Hz is below control.rate_hz = " + std::to_string(c.rate_hz) + " Hz");
  }
  return p;
}

}  // namespace cohelm::control
