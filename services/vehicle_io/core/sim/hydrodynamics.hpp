// 3-DoF horizontal-plane rigid-body + hydrodynamic model of a BlueROV2 (Fossen form):
//   M nu' + C_RB(nu) nu + C_A(nu_r) nu_r + D(nu_r) nu_r = tau + M_A nu_c'
// with nu = [u, v, r] the body velocity over ground, nu_c the water current in the body
// frame and nu_r = nu - nu_c the velocity through the water. Writing the hydrodynamic
// terms in nu_r is the same as M nu' + C(nu) nu + D(nu) nu = tau + tau_current with
// tau_current = C_A(nu) nu - C_A(nu_r) nu_r + D(nu) nu - D(nu_r) nu_r + M_A nu_c'.
// The centre of gravity is at the body origin; depth, roll and pitch are held (not modelled).
//
// Sign conventions (frames.hpp): body x forward, y LEFT, yaw CCW. The 3-DoF equations are
// the same in Fossen's forward/starboard/down frame and in this forward/left/up frame
// because both are right-handed (a rotation of pi about x maps one onto the other).
//
// Pure and deterministic; RigidBodyModel is a value type, thread-compatible.
#pragma once

#include "common/geometry/se2.hpp"
#include "services/vehicle_io/core/sim/types.hpp"

namespace cohelm::vehicle_io::sim {

/// BlueROV2 parameters, Wu 2018 (DESIGN.md section 5). The derivatives are the usual
/// hydrodynamic derivatives (negative for a stable, damped body): the added-mass matrix is
/// M_A = -diag(X_udot, Y_vdot, N_rdot) and D(nu) = -diag(X_u, Y_v, N_r) - diag(X_uu|u|, ...).
struct HydroParams {
  double mass_kg{11.5};           ///< default 11.5, range (0, 100], kg
  double iz_kg_m2{0.16};          ///< yaw inertia about the body origin, default 0.16, (0, 10], kg m^2
  double x_udot_kg{-5.5};         ///< surge added mass X_u', default -5.5, [-100, 0], kg
  double y_vdot_kg{-12.7};        ///< sway added mass Y_v', default -12.7, [-100, 0], kg
  double n_rdot_kg_m2{-0.12};     ///< yaw added inertia N_r', default -0.12, [-10, 0], kg m^2
  double x_u_n_s_m{-4.03};        ///< linear surge damping X_u, default -4.03, [-100, 0], N s/m
  double y_v_n_s_m{-6.22};        ///< linear sway damping Y_v, default -6.22, [-100, 0], N s/m
  double n_r_nm_s_rad{-0.07};     ///< linear yaw damping N_r, default -0.07, [-10, 0], N m s/rad
  double x_uu_n_s2_m2{-18.18};    ///< quadratic surge damping X_u|u|, default -18.18, [-200, 0], N s^2/m^2
  double y_vv_n_s2_m2{-21.66};    ///< quadratic sway damping Y_v|v|, default -21.66, [-200, 0], N s^2/m^2
  double n_rr_nm_s2_rad2{-1.55};  ///< quadratic yaw damping N_r|r|, default -1.55, [-20, 0], N m s^2/rad^2
};

/// Diagonal of M = M_RB + M_A: [kg, kg, kg m^2].
Tau inertia_diagonal(const HydroParams& p);

/// Damping force D(nu_r) nu_r (a resistance: same sign as nu_r), [N, N, N m].
Tau damping_force(const HydroParams& p, const BodyVelocity& nu_r);

/// Coriolis and centripetal force C_RB(nu) nu + C_A(nu_r) nu_r, [N, N, N m]. With no
/// current pass nu for both.
Tau coriolis_force(const HydroParams& p, const BodyVelocity& nu, const BodyVelocity& nu_r);

/// Steady speed at which a constant force f balances the damping of one axis:
/// f + lin * s + quad * s |s| = 0 with lin, quad the (negative) derivatives. Exact root.
double steady_speed(double force, double lin_derivative, double quad_derivative);

/// Pose (world, frames.hpp) and body velocity of the vehicle.
struct RigidBodyState {
  geometry::Pose2 pose{};  ///< x, y in m, theta in rad wrapped to [-pi, pi)
  BodyVelocity nu{};       ///< velocity over ground, body frame
};

/// The integrator. step() advances one fixed step with tau and the current held constant
/// (zero-order hold) using classical RK4.
class RigidBodyModel {
 public:
  explicit RigidBodyModel(const HydroParams& params = {}, const RigidBodyState& initial = {});

  /// Advances by dt_s (> 0; the caller keeps dt_s <= 1/200 s for accuracy) under the body
  /// force tau and the world-frame water current current_world_m_s (held over the step).
  void step(double dt_s, const Tau& tau, geometry::Vec2 current_world_m_s = {});

  const RigidBodyState& state() const { return state_; }
  void set_state(const RigidBodyState& s) { state_ = s; }
  const HydroParams& params() const { return params_; }

  /// nu' for the given state, force and world current (the right-hand side of the model).
  BodyVelocity acceleration(const RigidBodyState& s, const Tau& tau, geometry::Vec2 current_world_m_s) const;

 private:
  HydroParams params_;
  Tau inertia_;
  RigidBodyState state_;
};

}  // namespace cohelm::vehicle_io::sim
