#include "services/vehicle_io/core/sim/hydrodynamics.hpp"

#include <cmath>

namespace cohelm::vehicle_io::sim {

Tau inertia_diagonal(const HydroParams& p) {
  return {p.mass_kg - p.x_udot_kg, p.mass_kg - p.y_vdot_kg, p.iz_kg_m2 - p.n_rdot_kg_m2};
}

Tau damping_force(const HydroParams& p, const BodyVelocity& nu_r) {
  return {-(p.x_u_n_s_m + p.x_uu_n_s2_m2 * std::abs(nu_r.u_m_s)) * nu_r.u_m_s,
          -(p.y_v_n_s_m + p.y_vv_n_s2_m2 * std::abs(nu_r.v_m_s)) * nu_r.v_m_s,
          -(p.n_r_nm_s_rad + p.n_rr_nm_s2_rad2 * std::abs(nu_r.r_rad_s)) * nu_r.r_rad_s};
}

Tau coriolis_force(const HydroParams& p, const BodyVelocity& nu, const BodyVelocity& nu_r) {
  // C_RB(nu) nu = m omega x v (CG at the origin); C_A(nu_r) nu_r includes the Munk moment
  // (X_udot - Y_vdot) u_r v_r that turns a hull broadside to the flow.
  const double r = nu.r_rad_s;
  return {-p.mass_kg * nu.v_m_s * r + p.y_vdot_kg * nu_r.v_m_s * r,
          p.mass_kg * nu.u_m_s * r - p.x_udot_kg * nu_r.u_m_s * r,
          (p.x_udot_kg - p.y_vdot_kg) * nu_r.u_m_s * nu_r.v_m_s};
}

double steady_speed(double force, double lin_derivative, double quad_derivative) {
  // a s^2 + b s = |f| with a, b >= 0; the rationalised root stays exact when a -> 0.
  const double a = -quad_derivative;
  const double b = -lin_derivative;
  const double f = std::abs(force);
  if (f == 0.0) return 0.0;
  const double s = 2.0 * f / (b + std::sqrt(b * b + 4.0 * a * f));
  return std::copysign(s, force);
}

RigidBodyModel::RigidBodyModel(const HydroParams& params, const RigidBodyState& initial)
    : params_(params), inertia_(inertia_diagonal(params)), state_(initial) {}

BodyVelocity RigidBodyModel::acceleration(const RigidBodyState& s, const Tau& tau,
                                          geometry::Vec2 current_world_m_s) const {
  const geometry::Vec2 c = geometry::rotate(current_world_m_s, -s.pose.theta);
  const double r = s.nu.r_rad_s;
  const BodyVelocity nu_r{s.nu.u_m_s - c.x, s.nu.v_m_s - c.y, r};
  // A current constant in the world turns in the body frame as the vehicle yaws:
  // d/dt (R^T c_W) = -S(r) R^T c_W.
  const double cdot_u = r * c.y;
  const double cdot_v = -r * c.x;
  const Tau cor = coriolis_force(params_, s.nu, nu_r);
  const Tau damp = damping_force(params_, nu_r);
  return {(tau.x_n - cor.x_n - damp.x_n - params_.x_udot_kg * cdot_u) / inertia_.x_n,
          (tau.y_n - cor.y_n - damp.y_n - params_.y_vdot_kg * cdot_v) / inertia_.y_n,
          (tau.n_nm - cor.n_nm - damp.n_nm) / inertia_.n_nm};
}

namespace {

struct Derivative {
  double x, y, theta;
  BodyVelocity nu;
};

RigidBodyState advance(const RigidBodyState& s, const Derivative& d, double h) {
  return {{s.pose.x + h * d.x, s.pose.y + h * d.y, s.pose.theta + h * d.theta},
          {s.nu.u_m_s + h * d.nu.u_m_s, s.nu.v_m_s + h * d.nu.v_m_s, s.nu.r_rad_s + h * d.nu.r_rad_s}};
}

}  // namespace

void RigidBodyModel::step(double dt_s, const Tau& tau, geometry::Vec2 current_world_m_s) {
  auto deriv = [&](const RigidBodyState& s) {
    const geometry::Vec2 v = geometry::rotate({s.nu.u_m_s, s.nu.v_m_s}, s.pose.theta);
    return Derivative{v.x, v.y, s.nu.r_rad_s, acceleration(s, tau, current_world_m_s)};
  };
  const Derivative k1 = deriv(state_);
  const Derivative k2 = deriv(advance(state_, k1, 0.5 * dt_s));
  const Derivative k3 = deriv(advance(state_, k2, 0.5 * dt_s));
  const Derivative k4 = deriv(advance(state_, k3, dt_s));
  auto mix = [](double a, double b, double c, double d) { return (a + 2.0 * b + 2.0 * c + d) / 6.0; };
  const Derivative k{mix(k1.x, k2.x, k3.x, k4.x),
                     mix(k1.y, k2.y, k3.y, k4.y),
                     mix(k1.theta, k2.theta, k3.theta, k4.theta),
                     {mix(k1.nu.u_m_s, k2.nu.u_m_s, k3.nu.u_m_s, k4.nu.u_m_s),
                      mix(k1.nu.v_m_s, k2.nu.v_m_s, k3.nu.v_m_s, k4.nu.v_m_s),
                      mix(k1.nu.r_rad_s, k2.nu.r_rad_s, k3.nu.r_rad_s, k4.nu.r_rad_s)}};
  state_ = advance(state_, k, dt_s);
  state_.pose.theta = geometry::wrap_pi(state_.pose.theta);
}

}  // namespace cohelm::vehicle_io::sim
