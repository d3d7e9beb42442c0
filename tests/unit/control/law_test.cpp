// The law on its own: the error dynamics against the real geometry, the CLF condition,
// the Sontag decrease, the domain fallback.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "services/control/core/path_following_law.hpp"
#include "tests/unit/control/kinematics.hpp"

namespace cohelm::control {
namespace {

using geometry::kPi;

constexpr double kDeg = kPi / 180.0;

// 1 + rho e2 / cos e3: D needs it > 0.
double domain_factor(double e2, double e3, double rho) { return 1.0 + rho * e2 / std::cos(e3); }

std::vector<double> linspace(double lo, double hi, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(lo + (hi - lo) * i / (n - 1));
  return v;
}

TEST(ErrorDynamics, MatchesFiniteDifferencesOfTheTrueGeometry) {
  // e' = f + g omega must be what the errors measured on a real path do when the vehicle
  // moves with v_xi = V cos beta, v_eta = V sin beta, omega (any omega: V_r is resolved).
  ControlParams p;
  const double h = 1e-6;
  int checked = 0;
  for (double rho : {0.0, 0.8, -0.8}) {
    geometry::Path path({0, 0, 0.3}, {{3.0, rho}});
    for (double e2 : {-0.4, -0.1, 0.2, 0.45}) {
      for (double e3 : {-50 * kDeg, -10 * kDeg, 0.0, 25 * kDeg, 55 * kDeg}) {
        if (domain_factor(e2, e3, rho) < 0.2) continue;
        for (double V : {-0.25, 0.0, 0.2}) {
          for (double omega : {-0.4, 0.0, 0.3}) {
            const geometry::Pose2 q = test::pose_with_error(path, 1.5, e2, e3);
            const double beta = translation_direction(e2, V, p);
            const geometry::Pose2 q1 =
                test::integrate(q, {V * std::cos(beta), V * std::sin(beta), omega}, h, 1);
            const test::LateralError m1 = test::lateral_axis_error(path, q1, 1.5);
            ASSERT_TRUE(m1.ok);
            const ErrorDynamics d = error_dynamics(e2, e3, rho, V, beta);
            EXPECT_NEAR((m1.e2_m - e2) / h, d.f1_m_s + d.g1_m_rad * omega, 2e-5)
                << "rho " << rho << " e2 " << e2 << " e3 " << e3 << " V " << V << " w " << omega;
            EXPECT_NEAR((m1.e3_rad - e3) / h, d.f2_rad_s + d.g2 * omega, 2e-5);
            // eq. 9: the reference point moves at V_r.
            EXPECT_NEAR((m1.s_m - 1.5) / h, reference_speed(e2, e3, V, beta, omega, p), 2e-5);
            ++checked;
          }
        }
      }
    }
  }
  EXPECT_GT(checked, 400);
}

TEST(Clf, CurrentEstimateCancelsTheCrossTermOfV1) {
  // issue 15: the vehicle moves over ground with V (cos beta, sin beta) + R^T (w - w_hat)
  // (a current w, compensated by the estimate w_hat) and any omega. Measured on a real
  // path by finite differences: V0' = a0 + b omega + (R^T w~) . phi, and with the full
  // gradient (kappa = 1) the adaptation w_hat' = (k_w / K2) R phi makes
  // V1' = V0' - (K2 / k_w) w~ . w_hat' = a0 + b omega exactly, whatever w, w_hat, heading.
  ControlParams p;
  p.current_gain_1_s2 = 0.3;  // the world-frame estimate on (the default)
  p.drift_along_gain = 1.0;
  p.k2_1_m2 = 1.5;  // K2 != K3, so that a swapped weight shows
  p.k3_1_rad2 = 0.7;
  const double h = 1e-6;
  const double dt = 1e-3;  // for the adaptation step; w_hat' is linear in dt
  int checked = 0;
  for (double rho : {0.0, 0.8, -0.8}) {
    for (double theta0 : {0.3, 2.0}) {
      geometry::Path path({0, 0, theta0}, {{3.0, rho}});
      for (double e2 : {-0.12, 0.05, 0.14}) {
        for (double e3 : {-40 * kDeg, 0.0, 25 * kDeg}) {
          for (double V : {-0.2, 0.2}) {
            for (geometry::Vec2 w_err : {geometry::Vec2{0.1, 0.0}, geometry::Vec2{-0.03, 0.08}}) {
              const double omega = 0.15;
              const geometry::Pose2 q = test::pose_with_error(path, 1.5, e2, e3);
              const double beta = translation_direction(e2, V, p);
              const geometry::Vec2 wb = current_in_body(w_err, q.theta);
              const geometry::Pose2 q1 =
                  test::integrate(q, {V * std::cos(beta) + wb.x, V * std::sin(beta) + wb.y, omega}, h, 1);
              const test::LateralError m1 = test::lateral_axis_error(path, q1, 1.5);
              ASSERT_TRUE(m1.ok);
              const double v0_dot =
                  p.k2_1_m2 * e2 * (m1.e2_m - e2) / h + p.k3_1_rad2 * e3 * (m1.e3_rad - e3) / h;
              const ErrorDynamics d = error_dynamics(e2, e3, rho, V, beta);
              const double a0 = p.k2_1_m2 * e2 * d.f1_m_s + p.k3_1_rad2 * e3 * d.f2_rad_s;
              const double b = p.k2_1_m2 * e2 * d.g1_m_rad + p.k3_1_rad2 * e3 * d.g2;
              const geometry::Vec2 phi = current_regressor(e2, e3, rho, p);
              EXPECT_NEAR(v0_dot, a0 + b * omega + geometry::dot(wb, phi), 2e-5)
                  << "rho " << rho << " e2 " << e2 << " e3 " << e3 << " V " << V;
              const geometry::Vec2 w_hat0{0.02, -0.01};
              const geometry::Vec2 w_hat1 = current_update(w_hat0, {e2, e3, rho, V}, q.theta, dt, p);
              const geometry::Vec2 w_hat_dot = (1.0 / dt) * (w_hat1 - w_hat0);
              const double v1_dot =
                  v0_dot - p.k2_1_m2 / p.current_gain_1_s2 * geometry::dot(w_err, w_hat_dot);
              EXPECT_NEAR(v1_dot, a0 + b * omega, 2e-5) << "rho " << rho << " e2 " << e2 << " e3 " << e3;
              ++checked;
            }
          }
        }
      }
    }
  }
  EXPECT_GT(checked, 200);
  // On a line with e3 = 0 the along-track current is not observable: w_hat moves only
  // across the vehicle, by -k_w e2 dt (the lateral law d' = -k_d e2).
  const geometry::Vec2 w1 = current_update({}, {0.1, 0.0, 0.0, 0.2}, 0.0, 0.01, p);
  EXPECT_EQ(w1.x, 0.0);
  EXPECT_NEAR(w1.y, -p.current_gain_1_s2 * 0.1 * 0.01, 1e-15);
  // Gated: hovering, far from the path, outside D, gain 0.
  EXPECT_EQ(current_update({0.05, 0.0}, {0.1, 0.2, 0.5, 0.01}, 0.0, 0.01, p).y, 0.0);
  EXPECT_EQ(current_update({0.05, 0.0}, {0.2, 0.2, 0.5, 0.2}, 0.0, 0.01, p).y, 0.0);
  EXPECT_EQ(current_update({0.05, 0.0}, {0.1, 1.5, 0.5, 0.2}, 0.0, 0.01, p).y, 0.0);
  ControlParams off = p;
  off.current_gain_1_s2 = 0.0;
  EXPECT_EQ(current_update({0.05, 0.0}, {0.1, 0.2, 0.5, 0.2}, 0.0, 0.01, off).y, 0.0);
  // The norm is clamped to drift_max.
  const geometry::Vec2 big = current_update({0.3, 0.3}, {0.1, 0.2, 0.5, 0.2}, 0.0, 0.01, p);
  EXPECT_NEAR(geometry::norm(big), p.drift_max_m_s, 1e-12);
}

TEST(TranslationDirection, PointsAtThePathForwardAndReversing) {
  ControlParams p;
  for (double V : {0.2, -0.2, 0.0}) {
    for (double e2 : {-0.3, -0.01, 0.01, 0.3}) {
      const double beta = translation_direction(e2, V, p);
      const double v_eta = (V == 0.0 ? 1.0 : V) * std::sin(beta);
      EXPECT_GT(v_eta * e2, 0.0) << "V " << V << " e2 " << e2;  // e2 > 0: path on the left
    }
  }
  EXPECT_DOUBLE_EQ(translation_direction(5.0, 0.2, p), p.beta_max_rad);
  EXPECT_DOUBLE_EQ(translation_direction(5.0, -0.2, p), -p.beta_max_rad);
  EXPECT_DOUBLE_EQ(translation_direction(0.1, 0.2, p), std::atan(p.alpha_1_m * 0.1));
}

TEST(Clf, LgZeroOnlyAtAlignedHeadingAndThenLfNegative) {
  // Dense grid inside D. b = K2 e2 g1 + K3 e3 g2 = -(K2 e2^2 tan e3 + K3 e3 (1 + rho e2 /
  // cos e3)): both terms have the sign of e3, so b = 0 iff e3 = 0, and |b| >= K3 |e3| *
  // (1 + rho e2 / cos e3). At e3 = 0, a = -K2 |V| e2 sin(beta) < 0 for e2, V != 0.
  for (bool ff : {true, false}) {
    ControlParams p;
    p.curvature_feedforward = ff;
    p.k2_1_m2 = 2.0;
    p.k3_1_rad2 = 0.7;
    long n = 0;
    for (double rho : {-2.0, -1.0, -0.4, 0.0, 0.4, 1.0, 2.0}) {
      for (double V : {-0.3, -0.1, 0.02, 0.15, 0.3}) {
        for (double e2 : linspace(-0.5, 0.5, 41)) {
          for (double e3 : linspace(-80 * kDeg, 80 * kDeg, 41)) {
            const double g = domain_factor(e2, e3, rho);
            if (g < p.curvature_margin + 1e-9) continue;
            const LawOutput o = path_following_law({e2, e3, rho, V}, p);
            ASSERT_FALSE(o.fallback);
            ++n;
            if (e3 == 0.0) {
              EXPECT_EQ(o.b, 0.0);
              if (e2 != 0.0) {
                const double beta = translation_direction(e2, V, p);
                EXPECT_LT(o.a, 0.0) << "rho " << rho << " V " << V << " e2 " << e2;
                EXPECT_NEAR(o.a, -p.k2_1_m2 * std::abs(V) * e2 * std::sin(std::abs(beta) * (e2 > 0 ? 1 : -1)),
                            1e-15);
              }
            } else {
              EXPECT_LT(o.b * e3, 0.0);
              EXPECT_GE(std::abs(o.b), p.k3_1_rad2 * std::abs(e3) * g * (1.0 - 1e-12));
            }
          }
        }
      }
    }
    EXPECT_GT(n, 30000);
  }
}

TEST(Clf, ClosedLoopDerivativeIsTheSontagValueWhereUnsaturated) {
  // V0' computed from the true dynamics f + g u with the law's u must equal
  // -c0 b^2 - sqrt(a^2 + b^4) < 0: this checks the feedforward split and every sign.
  ControlParams p;
  p.omega_max_rad_s = 3.0;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ue2(-0.5, 0.5), ue3(-1.3, 1.3), urho(-1.5, 1.5), uV(-0.3, 0.3);
  int checked = 0;
  for (bool ff : {true, false}) {
    p.curvature_feedforward = ff;
    for (int i = 0; i < 20000; ++i) {
      const double e2 = ue2(rng), e3 = ue3(rng), rho = urho(rng), V = uV(rng);
      if (domain_factor(e2, e3, rho) < p.curvature_margin) continue;
      const LawOutput o = path_following_law({e2, e3, rho, V}, p);
      if (o.saturated) continue;
      const ErrorDynamics d = error_dynamics(e2, e3, rho, V, o.beta_rad);
      const double e2dot = d.f1_m_s + d.g1_m_rad * o.u_rad_s;
      const double e3dot = d.f2_rad_s + d.g2 * o.u_rad_s;
      const double v0dot = p.k2_1_m2 * e2 * e2dot + p.k3_1_rad2 * e3 * e3dot;
      const double expect = -p.c0_1_s * o.b * o.b - std::hypot(o.a, o.b * o.b);
      EXPECT_NEAR(v0dot, expect, 1e-9 * (1.0 + std::abs(expect)));
      EXPECT_LT(v0dot, 0.0);
      ++checked;
    }
  }
  EXPECT_GT(checked, 20000);
}

TEST(Sontag, NoCancellationForTinyB) {
  // For a < 0 and b -> 0 the gain tends to c0 and u to -c0 b; the naive (a + sqrt(a^2 +
  // b^4)) / b^2 loses every digit here.
  const double a = -0.3, b = 1e-5, c0 = 1.0;
  const long double al = a, bl = b;
  const long double b4 = bl * bl * bl * bl;
  const long double q = b4 / (bl * bl * (std::sqrt(al * al + b4) - al));
  const double ref = static_cast<double>(-(1.0L + q) * bl);
  EXPECT_NEAR(sontag_feedback(a, b, c0), ref, 1e-22);
  EXPECT_EQ(sontag_feedback(0.4, 0.0, c0), 0.0);
  EXPECT_DOUBLE_EQ(sontag_feedback(0.0, 0.5, c0), -(c0 + 1.0) * 0.5);  // hover: p = c0 + 1
}

TEST(Law, HoverTurnsOnlyTheHeading) {
  // V = 0: f = 0, so a = 0, p = c0 + 1, u = -(c0 + 1) b, and beta does not matter.
  ControlParams p;
  for (double e3 : {-0.7, -0.1, 0.3, 1.0}) {
    const LawOutput o = path_following_law({0.25, e3, 0.5, 0.0}, p);
    EXPECT_EQ(o.a, 0.0);
    EXPECT_EQ(o.u_ff_rad_s, 0.0);
    EXPECT_NEAR(o.u_unsat_rad_s, -(p.c0_1_s + 1.0) * o.b, 1e-15);
    EXPECT_GT(o.u_rad_s * e3, 0.0);
  }
}

TEST(Law, OnACurveTheFeedforwardHoldsTheTurnRate) {
  // On the path, aligned: the yaw rate of the path itself, rho V, with the feedforward;
  // 0 without it (the reason the plain formula slides on e3 = 0).
  ControlParams p;
  EXPECT_NEAR(path_following_law({0.0, 0.0, 0.8, 0.2}, p).u_rad_s, 0.16, 1e-15);
  EXPECT_NEAR(path_following_law({0.0, 0.0, -0.8, -0.2}, p).u_rad_s, 0.16, 1e-15);
  p.curvature_feedforward = false;
  EXPECT_EQ(path_following_law({0.0, 0.0, 0.8, 0.2}, p).u_rad_s, 0.0);
}

TEST(Law, FallbackOutsideTheDomainIsFiniteContinuousAndTurnsTowardThePath) {
  ControlParams p;
  const double lim = 0.5 * kPi - p.e3_margin_rad;
  int n = 0;
  double min_turn = 1e9;
  for (double rho : {-1.0, 0.0, 0.7}) {
    for (double V : {-0.3, 0.0, 0.2}) {
      for (double e2 : linspace(-1.5, 1.5, 31)) {
        for (double e3 : linspace(-kPi, kPi, 73)) {
          const LawOutput o = path_following_law({e2, e3, rho, V}, p);
          ASSERT_TRUE(std::isfinite(o.u_rad_s) && std::isfinite(o.beta_rad) && std::isfinite(o.a) &&
                      std::isfinite(o.b));
          ASSERT_LE(std::abs(o.u_rad_s), p.omega_max_rad_s);
          const bool outside = std::abs(e3) > lim ||
                               domain_factor(e2, std::clamp(e3, -lim, lim), rho) < p.curvature_margin - 1e-12;
          EXPECT_EQ(o.fallback, outside) << e2 << " " << e3 << " " << rho;
          if (std::abs(e3) > lim) {
            // Heading far off: no feedforward there, so u = -p b turns toward the path's
            // heading, at least at c0 K3 |e3| (1 + rho e2 / cos e3) >= c0 K3 lim margin.
            EXPECT_GT(o.u_rad_s * e3, 0.0) << e2 << " " << e3 << " " << rho;
            EXPECT_GE(std::abs(o.u_rad_s),
                      std::min(p.omega_max_rad_s, p.c0_1_s * p.k3_1_rad2 * lim * p.curvature_margin));
            min_turn = std::min(min_turn, std::abs(o.u_rad_s));
            ++n;
          }
        }
      }
    }
  }
  EXPECT_GT(n, 1000);
  std::printf("fallback: slowest turn toward the path heading %.3f rad/s\n", min_turn);
  // Continuity across the edges of D: the clamp is continuous, so is u.
  for (double rho : {0.0, 0.7}) {
    const LawOutput in = path_following_law({0.05, lim - 1e-9, rho, 0.2}, p);
    const LawOutput out = path_following_law({0.05, lim + 1e-9, rho, 0.2}, p);
    EXPECT_NEAR(in.u_unsat_rad_s, out.u_unsat_rad_s, 1e-6);
  }
  const double e2_edge = -(1.0 - p.curvature_margin) / 0.7;  // at e3 = 0, rho = 0.7
  const LawOutput a = path_following_law({e2_edge + 1e-9, 0.1, 0.7, 0.2}, p);
  const LawOutput b = path_following_law({e2_edge - 1e-9, 0.1, 0.7, 0.2}, p);
  EXPECT_NEAR(a.u_unsat_rad_s, b.u_unsat_rad_s, 1e-6);
  // Past the centre of curvature: finite, flagged, and still translating toward the path.
  const LawOutput past = path_following_law({-2.0, 0.0, 0.7, 0.2}, p);
  EXPECT_TRUE(past.fallback);
  EXPECT_LT(past.beta_rad, 0.0);
}

TEST(Law, ExtremeFiniteInputsGiveFiniteOutputs) {
  ControlParams p;
  for (double e2 : {-20.0, -1e-300, 0.0, 1e-300, 20.0}) {
    for (double e3 : {-kPi, -0.5 * kPi, -1e-300, 0.0, 0.5 * kPi, kPi}) {
      for (double rho : {-100.0, -1e-300, 0.0, 100.0}) {
        for (double V : {-5.0, 0.0, 1e-300, 5.0}) {
          const LawOutput o = path_following_law({e2, e3, rho, V}, p);
          ASSERT_TRUE(std::isfinite(o.u_rad_s) && std::isfinite(o.beta_rad))
              << e2 << " " << e3 << " " << rho << " " << V;
        }
      }
    }
  }
}

}  // namespace
}  // namespace cohelm::control
