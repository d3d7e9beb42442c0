#include "services/vehicle_io/core/sim/hydrodynamics.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace cohelm::vehicle_io::sim;
using cohelm::geometry::kPi;

namespace {

constexpr double kDt = 0.002;

// The textbook root of f = b s + a s^2 (s > 0), written independently of steady_speed().
double quadratic_root(double f, double b, double a) {
  return (-b + std::sqrt(b * b + 4.0 * a * f)) / (2.0 * a);
}

RigidBodyState run(const HydroParams& p, const Tau& tau, double seconds, RigidBodyState s0 = {}) {
  RigidBodyModel m(p, s0);
  const int n = static_cast<int>(std::lround(seconds / kDt));
  for (int i = 0; i < n; ++i) m.step(kDt, tau);
  return m.state();
}

double kinetic_energy(const HydroParams& p, const BodyVelocity& nu) {
  const Tau m = inertia_diagonal(p);
  return 0.5 * (m.x_n * nu.u_m_s * nu.u_m_s + m.y_n * nu.v_m_s * nu.v_m_s + m.n_nm * nu.r_rad_s * nu.r_rad_s);
}

}  // namespace

TEST(Hydrodynamics, InertiaIncludesAddedMass) {
  const Tau m = inertia_diagonal(HydroParams{});
  EXPECT_DOUBLE_EQ(m.x_n, 17.0);
  EXPECT_DOUBLE_EQ(m.y_n, 24.2);
  EXPECT_DOUBLE_EQ(m.n_nm, 0.28);
}

TEST(Hydrodynamics, SteadySurgeSpeedMatchesDamping) {
  const HydroParams p;
  for (double f : {5.0, 20.0, 60.0}) {
    const double expected = quadratic_root(f, 4.03, 18.18);
    EXPECT_NEAR(steady_speed(f, p.x_u_n_s_m, p.x_uu_n_s2_m2), expected, 1e-12);
    // Time constant at these speeds is below 1 s; 15 s settles to far below 1e-6.
    const RigidBodyState s = run(p, {f, 0.0, 0.0}, 15.0);
    EXPECT_NEAR(s.nu.u_m_s, expected, 1e-6) << f;
    EXPECT_NEAR(s.nu.v_m_s, 0.0, 1e-12);
    EXPECT_NEAR(s.nu.r_rad_s, 0.0, 1e-12);
  }
  // 20 N forward -> 0.9438 m/s (hand: 40 / (4.03 + sqrt(4.03^2 + 4 * 18.18 * 20))).
  EXPECT_NEAR(quadratic_root(20.0, 4.03, 18.18), 0.9438, 1e-4);
  // Reverse is symmetric.
  EXPECT_NEAR(run(p, {-20.0, 0.0, 0.0}, 15.0).nu.u_m_s, -quadratic_root(20.0, 4.03, 18.18), 1e-6);
}

TEST(Hydrodynamics, SteadySwaySpeedMatchesDamping) {
  const HydroParams p;
  for (double f : {3.0, 15.0, -15.0}) {
    const double expected = std::copysign(quadratic_root(std::abs(f), 6.22, 21.66), f);
    EXPECT_NEAR(steady_speed(f, p.y_v_n_s_m, p.y_vv_n_s2_m2), expected, 1e-12);
    // Sway is the slowest axis (M = 24.2 kg): 30 s settles 3 N to far below 1e-6.
    const RigidBodyState s = run(p, {0.0, f, 0.0}, 30.0);
    EXPECT_NEAR(s.nu.v_m_s, expected, 1e-6) << f;
    EXPECT_NEAR(s.nu.u_m_s, 0.0, 1e-12);
  }
}

TEST(Hydrodynamics, SteadyYawRateMatchesDamping) {
  const HydroParams p;
  for (double n : {0.2, 1.0, -2.0}) {
    const double expected = std::copysign(quadratic_root(std::abs(n), 0.07, 1.55), n);
    const RigidBodyState s = run(p, {0.0, 0.0, n}, 10.0);
    EXPECT_NEAR(s.nu.r_rad_s, expected, 1e-6) << n;
  }
  // 1 N m -> 0.781 rad/s.
  EXPECT_NEAR(quadratic_root(1.0, 0.07, 1.55), 0.7809, 1e-4);
}

TEST(Hydrodynamics, LinearDampingOnlyGivesExponentialDecay) {
  // Without quadratic damping surge decays with the time constant M/|X_u| = 17/4.03 s.
  HydroParams p;
  p.x_uu_n_s2_m2 = 0.0;
  const double tau_s = 17.0 / 4.03;
  const RigidBodyState s = run(p, {}, tau_s, {{}, {0.5, 0.0, 0.0}});
  EXPECT_NEAR(s.nu.u_m_s, 0.5 * std::exp(-1.0), 1e-4);
}

TEST(Hydrodynamics, CoriolisConservesEnergyWithoutDamping) {
  // C_RB and C_A are skew-symmetric: with no damping and no force the kinetic energy stays
  // constant while it moves between the axes. A sign error in any Coriolis term breaks it.
  HydroParams p;
  p.x_u_n_s_m = p.y_v_n_s_m = p.n_r_nm_s_rad = 0.0;
  p.x_uu_n_s2_m2 = p.y_vv_n_s2_m2 = p.n_rr_nm_s2_rad2 = 0.0;
  const RigidBodyState s0{{}, {0.4, 0.2, 0.5}};
  const double e0 = kinetic_energy(p, s0.nu);
  RigidBodyModel m(p, s0);
  double max_u_change = 0.0;
  for (int i = 0; i < 2500; ++i) {
    m.step(kDt, {});
    max_u_change = std::max(max_u_change, std::abs(m.state().nu.u_m_s - 0.4));
  }
  EXPECT_NEAR(kinetic_energy(p, m.state().nu), e0, 1e-9 * e0);
  EXPECT_GT(max_u_change, 0.05);  // the energy did move between axes
}

TEST(Hydrodynamics, EnergyDecaysWithDamping) {
  const HydroParams p;
  RigidBodyModel m(p, {{}, {0.5, -0.3, 0.8}});
  double e = kinetic_energy(p, m.state().nu);
  for (int i = 0; i < 2000; ++i) {
    m.step(kDt, {});
    const double e_next = kinetic_energy(p, m.state().nu);
    ASSERT_LT(e_next, e) << i;
    e = e_next;
  }
}

TEST(Hydrodynamics, MunkMomentTurnsHullBroadside) {
  // Moving forward and sliding left, the flow meets the hull from the front-left; the
  // Munk moment (X_udot - Y_vdot) u v turns the nose right (CW), away from the flow.
  const HydroParams p;
  const RigidBodyModel m(p);
  const BodyVelocity a = m.acceleration({{}, {0.5, 0.1, 0.0}}, {}, {});
  const double munk = (p.x_udot_kg - p.y_vdot_kg) * 0.5 * 0.1;  // 0.36 N m
  EXPECT_NEAR(a.r_rad_s, -munk / 0.28, 1e-12);
  EXPECT_LT(a.r_rad_s, 0.0);
}

TEST(Hydrodynamics, KinematicsFollowFrames) {
  const HydroParams p;
  // Heading +y (pi/2): surge moves the vehicle up the map.
  RigidBodyModel m(p, {{1.0, 2.0, 0.5 * kPi}, {0.3, 0.0, 0.0}});
  m.step(kDt, {});
  EXPECT_NEAR(m.state().pose.x, 1.0, 1e-9);
  EXPECT_GT(m.state().pose.y, 2.0 + 0.99 * 0.3 * kDt);
  // Heading +x: positive sway (left) moves +y.
  RigidBodyModel s(p, {{0.0, 0.0, 0.0}, {0.0, 0.3, 0.0}});
  s.step(kDt, {});
  EXPECT_GT(s.state().pose.y, 0.0);
  // Positive yaw rate turns CCW; heading stays wrapped.
  RigidBodyModel r(p, {{0.0, 0.0, kPi - 1e-4}, {0.0, 0.0, 0.5}});
  r.step(kDt, {});
  EXPECT_NEAR(r.state().pose.theta, -kPi - 1e-4 + 0.5 * kDt, 1e-5);
}

TEST(Hydrodynamics, CircleRadiusFromTurningKinematics) {
  // A hull held at constant u and r (forces chosen so) goes round a circle of radius u/r.
  // Integrate the pose alone by feeding the exact steady force each step.
  const HydroParams p;
  const BodyVelocity nu{0.4, 0.0, 0.4};
  const Tau d = damping_force(p, nu);
  const Tau c = coriolis_force(p, nu, nu);
  const Tau tau{d.x_n + c.x_n, d.y_n + c.y_n, d.n_nm + c.n_nm};
  RigidBodyModel m(p, {{0.0, 0.0, 0.0}, nu});
  const double period = 2.0 * kPi / 0.4;
  const int n = static_cast<int>(std::lround(period / kDt));
  double max_dist_err = 0.0;
  for (int i = 0; i < n; ++i) {
    m.step(kDt, tau);
    // Centre at (0, +1) for a left turn of radius 1 starting at the origin heading +x.
    const double r = std::hypot(m.state().pose.x, m.state().pose.y - 1.0);
    max_dist_err = std::max(max_dist_err, std::abs(r - 1.0));
  }
  EXPECT_LT(max_dist_err, 1e-6);
  EXPECT_NEAR(m.state().nu.v_m_s, 0.0, 1e-9);
  EXPECT_NEAR(m.state().pose.x, 0.0, 1e-3);
  EXPECT_NEAR(m.state().pose.y, 0.0, 1e-3);
}

TEST(Hydrodynamics, SpinningHullCarriedByCurrentStaysWithTheWater) {
  // A hull moving with the water has no relative flow whatever it does in yaw: its world
  // velocity stays the current's while its spin decays. This needs the body-frame current
  // to turn with the hull (the M_A nu_c' term).
  const HydroParams p;
  const cohelm::geometry::Vec2 current{0.15, -0.25};
  const double theta0 = 0.4;
  const cohelm::geometry::Vec2 c_body = cohelm::geometry::rotate(current, -theta0);
  RigidBodyModel m(p, {{0.0, 0.0, theta0}, {c_body.x, c_body.y, 1.2}});
  for (int i = 0; i < 2500; ++i) {
    m.step(kDt, {}, current);
    const auto& s = m.state();
    const cohelm::geometry::Vec2 w = cohelm::geometry::rotate({s.nu.u_m_s, s.nu.v_m_s}, s.pose.theta);
    ASSERT_NEAR(w.x, current.x, 1e-9) << i;
    ASSERT_NEAR(w.y, current.y, 1e-9) << i;
  }
  EXPECT_LT(m.state().nu.r_rad_s, 0.3);  // the spin decayed
  EXPECT_NEAR(m.state().pose.x, 0.15 * 5.0, 1e-8);
}
