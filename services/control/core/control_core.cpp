#include "services/control/core/control_core.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/geometry/frames.hpp"
#include "common/stickmap/guidance_range.hpp"
#include "services/control/core/smooth_step.hpp"
#include "services/control/core/stick_map.hpp"

namespace cohelm::control {
namespace {

constexpr double kNsToS = 1e-9;
// A ramp of n equal steps must end on its n-th step, not one later by rounding.
constexpr double kSigmaSnap = 1e-9;

InputCheck fail(InputFault f, const char* field) { return {f, field}; }

// Non-finite first, so that a NaN is reported as such and not as out of range.
bool check_field(double v, double abs_max, const char* field, InputCheck& out) {
  if (!std::isfinite(v)) {
    out = fail(InputFault::kNonFinite, field);
    return false;
  }
  if (std::abs(v) > abs_max) {
    out = fail(InputFault::kOutOfRange, field);
    return false;
  }
  return true;
}

bool all_finite(const ControlOutputs& o) {
  const double v[] = {o.command.v_xi_m_s,   o.command.v_eta_m_s,    o.command.omega_rad_s,
                      o.guidance.phi_d_rad, o.guidance.kp_n_rad,    o.guidance.kd_n_s_rad,
                      o.guidance.blend,     o.status.beta_rad,      o.status.u_rad_s,
                      o.status.v_r_m_s,     o.status.omega_r_rad_s, o.status.v0,
                      o.status.u_law_rad_s};
  return std::all_of(std::begin(v), std::end(v), [](double x) { return std::isfinite(x); });
}

}  // namespace

InputCheck check_operator(const OperatorSample& s, const ControlParams& p) {
  InputCheck c;
  if (!check_field(s.stick_x, 1.0, "stick_x", c)) return c;
  if (!check_field(s.phi_y_rad, p.phi_input_max_rad, "phi_y_rad", c)) return c;
  if (!check_field(s.speed_m_s, p.speed_input_max_m_s, "speed_m_s", c)) return c;
  if (static_cast<int>(s.mode_request) > static_cast<int>(ModeRequest::kCc)) {
    return fail(InputFault::kOutOfRange, "mode_request");
  }
  return c;
}

InputCheck check_path(const PathSample& s, const ControlParams& p) {
  InputCheck c;
  if (!s.valid) return c;
  if (!check_field(s.e2_m, p.e2_input_max_m, "e2_m", c)) return c;
  if (!check_field(s.e3_rad, geometry::kPi, "e3_rad", c)) return c;
  if (!check_field(s.rho_1_m, p.rho_input_max_1_m, "rho_1_m", c)) return c;
  return c;
}

double blend_profile(double sigma) { return quintic_step(sigma); }

ControlCore::ControlCore(const ControlParams& params) : params_(params), mode_(params.initial_mode) {
  check_params(params_);
}

bool ControlCore::fresh(std::int64_t stamp_ns, std::int64_t now_ns, double timeout_s) const {
  // In double: an absurd stamp must not overflow a signed subtraction.
  const double age_s = (static_cast<double>(now_ns) - static_cast<double>(stamp_ns)) * kNsToS;
  return age_s >= -params_.future_tolerance_s && age_s <= timeout_s;
}

ControlOutputs ControlCore::step(const ControlInputs& in, std::int64_t now_ns) {
  const ControlParams& p = params_;
  double dt_s = 0.0;
  if (last_now_ns_) {
    dt_s = std::clamp((static_cast<double>(now_ns) - static_cast<double>(*last_now_ns_)) * kNsToS, 0.0,
                      p.dt_max_s);
  }
  last_now_ns_ = now_ns;

  ControlOutputs out;
  const bool op_ok = in.op && check_operator(*in.op, p).ok() && in.op->device_ok &&
                     fresh(in.op->stamp_ns, now_ns, p.operator_timeout_s);
  if (!op_ok) {
    // Dead man: everything zero at once, and any later re-engagement starts from w_b = 0.
    sigma_ = 0.0;
    source_ = LawSource::kNone;
    drift_m_s_ = 0.0;
    current_m_s_ = {};
    sigma_current_ = 0.0;
    current_hold_s_ = 0.0;
    out.command.mode = mode_;
    out.status.mode = mode_;
    out.status.reason = AssistReason::kDeadman;
    return out;
  }
  const OperatorSample& op = *in.op;
  const Mode mode_before = mode_;
  if (op.mode_request == ModeRequest::kMc) mode_ = Mode::kMc;
  if (op.mode_request == ModeRequest::kCc) mode_ = Mode::kCc;
  if (mode_ != mode_before) {  // issue 15: a new trial, a new estimate
    drift_m_s_ = 0.0;
    current_m_s_ = {};
    sigma_current_ = 0.0;
    current_hold_s_ = 0.0;
  }
  const double V = op.speed_m_s;

  const bool path_fresh =
      in.path && check_path(*in.path, p).ok() && fresh(in.path->stamp_ns, now_ns, p.path_timeout_s);
  const bool path_usable = path_fresh && in.path->valid;
  const bool vehicle_ok = in.vehicle && fresh(in.vehicle->stamp_ns, now_ns, p.vehicle_timeout_s);
  if (vehicle_ok && std::isfinite(in.vehicle->yaw_rad)) yaw_rad_ = in.vehicle->yaw_rad;
  // issue 15: a vehicle lost and back (failsafe, cut tether) starts a recovery the
  // estimates must not learn from (law.drift_resume_s).
  if (!vehicle_ok && vehicle_seen_) since_vehicle_back_s_ = 0.0;
  if (vehicle_ok) {
    if (vehicle_seen_ && dt_s > 0.0) since_vehicle_back_s_ += dt_s;
    vehicle_seen_ = true;
  }

  AssistReason reason = AssistReason::kActive;
  if (mode_ == Mode::kMc) {
    reason = AssistReason::kManualMode;
  } else if (!vehicle_ok) {
    reason = AssistReason::kNoVehicle;
  } else if (op.assist_off) {
    reason = AssistReason::kOperatorOff;
  } else if (!path_fresh) {
    reason = AssistReason::kPathStale;
  } else if (!path_usable) {
    reason = AssistReason::kPathInvalid;
  }
  const bool wanted = reason == AssistReason::kActive;

  // Hand-over. The held output is only faded out, never blended into a live one: a
  // switch from held to live values at w_b > 0 would step the command, so a path that
  // comes back during a fade-out waits for w_b = 0 and then blends in from there.
  const double up = p.blend_time_s > 0.0 ? dt_s / p.blend_time_s : 1.0;
  const double down = p.fade_out_s > 0.0 ? dt_s / p.fade_out_s : 1.0;
  if (wanted && !(source_ == LawSource::kHeld && sigma_ > 0.0)) {
    source_ = LawSource::kLive;
    sigma_ = sigma_ + up > 1.0 - kSigmaSnap ? 1.0 : sigma_ + up;
  } else {
    if (source_ == LawSource::kLive && !path_usable) source_ = LawSource::kHeld;
    sigma_ = sigma_ - down < kSigmaSnap ? 0.0 : sigma_ - down;
    if (sigma_ == 0.0) source_ = LawSource::kNone;
  }

  LawInput law_in{0.0, 0.0, 0.0, V};
  LawOutput law;
  if (source_ == LawSource::kLive) {
    law_in = {in.path->e2_m, in.path->e3_rad, in.path->rho_1_m, V};
    law = path_following_law(law_in, p);
    held_ = law;
    held_in_ = law_in;
  } else if (source_ == LawSource::kHeld) {
    law = held_;
    law_in = held_in_;
    law_in.speed_m_s = V;
  }
  const double wb = blend_profile(sigma_);
  // issue 15: the current estimate adapts on live errors while the assistance acts, and is
  // held otherwise. Its compensation blends in with the assistance, stays through a path
  // gap or a stale path in CC for at most drift_hold_s (the water does not change with the
  // tape: without it a head-on current stalls the vehicle in the gap), and fades out
  // like the assistance in MC, with the assistance-off button and without a vehicle.
  if (wanted) {
    current_hold_s_ = 0.0;
    sigma_current_ = sigma_current_ + up > 1.0 - kSigmaSnap ? 1.0 : sigma_current_ + up;
  } else if (mode_ == Mode::kCc &&
             (reason == AssistReason::kPathStale || reason == AssistReason::kPathInvalid) &&
             current_hold_s_ + dt_s <= p.drift_hold_s) {
    current_hold_s_ += dt_s;
  } else {
    sigma_current_ = sigma_current_ - down < kSigmaSnap ? 0.0 : sigma_current_ - down;
  }
  if (source_ == LawSource::kLive && wanted && since_vehicle_back_s_ >= p.drift_resume_s) {
    drift_m_s_ = drift_update(drift_m_s_, law_in.e2_m, V, dt_s, p);
    current_m_s_ = current_update(current_m_s_, law_in, yaw_rad_, dt_s, p);
  }
  const double wc = quintic_step(sigma_current_);
  const geometry::Vec2 c_body = current_in_body(current_m_s_, yaw_rad_) + geometry::Vec2{0.0, drift_m_s_};

  const double beta = wb * law.beta_rad;
  // Commanded through the water so that the velocity over ground is V (cos beta, sin beta).
  double v_xi = V * std::cos(beta) - wc * c_body.x;
  double v_eta = V * std::sin(beta) - wc * c_body.y;
  const double v_big = std::max(std::abs(v_xi), std::abs(v_eta));
  if (v_big > p.v_max_m_s) {
    v_xi *= p.v_max_m_s / v_big;
    v_eta *= p.v_max_m_s / v_big;
  }
  // In both modes the vehicle turns with the stick; in CC the guidance moves the stick.
  const double omega = std::clamp(stick_to_yaw_rate(op.phi_y_rad, p), -p.omega_max_rad_s, p.omega_max_rad_s);
  out.command = {v_xi, v_eta, omega, mode_};

  out.guidance.blend = wb;
  out.guidance.active = wb > 0.0;
  out.guidance.phi_d_rad = wb * yaw_rate_to_stick(law.u_rad_s, p);
  out.guidance.kp_n_rad = wb * p.guidance_kp_n_rad;
  out.guidance.kd_n_s_rad = wb * p.guidance_kd_n_s_rad;

  StatusOut& st = out.status;
  st.mode = mode_;
  st.assist_active = wanted && source_ == LawSource::kLive;
  st.reason = reason;
  st.blend = wb;
  st.speed_m_s = V;
  st.beta_rad = beta;
  st.u_rad_s = wb * law.u_rad_s;
  st.omega_rad_s = omega;
  st.v_r_m_s = reference_speed(law_in.e2_m, law_in.e3_rad, V, beta, omega, p);
  st.omega_r_rad_s = law_in.rho_1_m * st.v_r_m_s;
  st.v0 = lyapunov_value(law_in.e2_m, law_in.e3_rad, p);
  st.e2_m = law_in.e2_m;
  st.e3_rad = law_in.e3_rad;
  st.rho_1_m = law_in.rho_1_m;
  st.u_law_rad_s = law.u_rad_s;
  st.law_fallback = law.fallback;
  st.law_saturated = law.saturated;
  st.source = source_;
  st.current_m_s = current_m_s_;
  st.drift_m_s = drift_m_s_;
  st.compensation_weight = wc;

  const GuidanceOut& gd = out.guidance;
  if (!all_finite(out) ||
      !stickmap::guidance_out_of_range(gd.phi_d_rad, gd.kp_n_rad, gd.kd_n_s_rad, gd.blend).empty()) {
    // Unreachable with checked inputs; kept so that no path can send a NaN to a thruster
    // or a guidance sample the console would drop.
    ControlOutputs zero;
    zero.command.mode = mode_;
    zero.status.mode = mode_;
    zero.status.reason = reason;
    return zero;
  }
  return out;
}

}  // namespace cohelm::control
