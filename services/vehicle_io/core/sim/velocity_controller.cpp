#include "services/vehicle_io/core/sim/velocity_controller.hpp"

#include <algorithm>
#include <cmath>

namespace cohelm::vehicle_io::sim {

namespace {

bool finite(const BodyVelocity& v) {
  return std::isfinite(v.u_m_s) && std::isfinite(v.v_m_s) && std::isfinite(v.r_rad_s);
}

struct Axis {
  double m;          // inertia
  double kp, ki;     // gains
  double max_i;      // integral clamp
  double e;          // velocity error
  double shortfall;  // commanded - achieved at the last step
};

// Feedback of one axis. The integral i is a force so that its clamp is in N (N m).
double pi_axis(const Axis& a, double dt, double& i) {
  // Saturated toward +: do not integrate a positive error further (and vice versa);
  // the relative threshold ignores rounding in the allocator.
  const double tol = 1e-9 * (1.0 + a.max_i);
  const bool blocked = (a.shortfall > tol && a.e > 0.0) || (a.shortfall < -tol && a.e < 0.0);
  if (!blocked) i = std::clamp(i + dt * a.m * a.ki * a.e, -a.max_i, a.max_i);
  return a.m * a.kp * a.e + i;
}

}  // namespace

VelocityController::VelocityController(const HydroParams& model, const VelocityControllerParams& params)
    : model_(model), params_(params), inertia_(inertia_diagonal(model)) {}

void VelocityController::reset() {
  ref_ = {};
  expected_ = {};
  started_ = false;
  integral_ = {};
  last_command_ = {};
  last_achieved_ = {};
}

Tau VelocityController::update(const BodyVelocity& sp, const BodyVelocity& nu, double dt_s) {
  if (!finite(sp) || !finite(nu) || !std::isfinite(dt_s)) {
    reset();
    return {};
  }
  const VelocityControllerParams& p = params_;
  const double dt = std::max(dt_s, 0.0);
  if (!started_) {
    ref_ = nu;
    expected_ = nu;
    started_ = true;
  }
  BodyVelocity acc{};
  if (p.reference_time_s > 0.0) {
    const double k = 1.0 - std::exp(-dt / p.reference_time_s);
    ref_ = {ref_.u_m_s + k * (sp.u_m_s - ref_.u_m_s), ref_.v_m_s + k * (sp.v_m_s - ref_.v_m_s),
            ref_.r_rad_s + k * (sp.r_rad_s - ref_.r_rad_s)};
    acc = {(sp.u_m_s - ref_.u_m_s) / p.reference_time_s, (sp.v_m_s - ref_.v_m_s) / p.reference_time_s,
           (sp.r_rad_s - ref_.r_rad_s) / p.reference_time_s};
  } else {
    ref_ = sp;
  }
  // The feed-forward force reaches the hull only through the thrusters' lag, so the hull
  // can at best follow the reference lagged by it; feeding back against the reference
  // itself would push harder during every rise and overshoot.
  const double ka = p.actuator_time_s > 0.0 ? 1.0 - std::exp(-dt / p.actuator_time_s) : 1.0;
  expected_ = {expected_.u_m_s + ka * (ref_.u_m_s - expected_.u_m_s),
               expected_.v_m_s + ka * (ref_.v_m_s - expected_.v_m_s),
               expected_.r_rad_s + ka * (ref_.r_rad_s - expected_.r_rad_s)};

  const Tau shortfall{last_command_.x_n - last_achieved_.x_n, last_command_.y_n - last_achieved_.y_n,
                      last_command_.n_nm - last_achieved_.n_nm};
  const Tau fb{pi_axis({inertia_.x_n, p.kp_u_1_s, p.ki_u_1_s2, p.integral_max_x_n, expected_.u_m_s - nu.u_m_s,
                        shortfall.x_n},
                       dt, integral_.x_n),
               pi_axis({inertia_.y_n, p.kp_v_1_s, p.ki_v_1_s2, p.integral_max_y_n, expected_.v_m_s - nu.v_m_s,
                        shortfall.y_n},
                       dt, integral_.y_n),
               pi_axis({inertia_.n_nm, p.kp_r_1_s, p.ki_r_1_s2, p.integral_max_n_nm,
                        expected_.r_rad_s - nu.r_rad_s, shortfall.n_nm},
                       dt, integral_.n_nm)};

  Tau ff = damping_force(model_, ref_);
  ff.x_n += inertia_.x_n * acc.u_m_s;
  ff.y_n += inertia_.y_n * acc.v_m_s;
  ff.n_nm += inertia_.n_nm * acc.r_rad_s;
  if (p.coriolis_feedforward) {
    const Tau cor = coriolis_force(model_, ref_, ref_);
    ff = {ff.x_n + cor.x_n, ff.y_n + cor.y_n, ff.n_nm + cor.n_nm};
  }
  last_command_ = {ff.x_n + fb.x_n, ff.y_n + fb.y_n, ff.n_nm + fb.n_nm};
  last_achieved_ = last_command_;
  return last_command_;
}

}  // namespace cohelm::vehicle_io::sim
