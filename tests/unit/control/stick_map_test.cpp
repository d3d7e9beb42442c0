// h and its inverse: shape, round trips, and the dead band choice.
#include <gtest/gtest.h>

#include <cmath>

#include "services/control/core/stick_map.hpp"

namespace cohelm::control {
namespace {

ControlParams shaped(double deadband, double rounding) {
  ControlParams p;
  p.phi_deadband_rad = deadband;
  p.stick_rounding = rounding;
  return p;
}

TEST(StickMap, OddMonotoneSaturatingWithDeadBand) {
  for (const ControlParams& p : {ControlParams{}, shaped(0.0, 0.5), shaped(0.1, 0.01)}) {
    EXPECT_EQ(stick_to_yaw_rate(0.0, p), 0.0);
    EXPECT_EQ(stick_to_yaw_rate(p.phi_deadband_rad, p), 0.0);
    EXPECT_DOUBLE_EQ(stick_to_yaw_rate(p.phi_max_rad, p), p.omega_max_rad_s);
    EXPECT_DOUBLE_EQ(stick_to_yaw_rate(1.4, p), p.omega_max_rad_s);
    const int n = 20000;
    double prev = -1.0;
    for (int i = 0; i <= n; ++i) {
      const double phi = 0.4 * i / n;
      const double w = stick_to_yaw_rate(phi, p);
      EXPECT_DOUBLE_EQ(stick_to_yaw_rate(-phi, p), -w);
      if (phi > p.phi_deadband_rad && phi < p.phi_max_rad) {
        EXPECT_GT(w, prev) << "not strictly increasing at " << phi;
      } else {
        EXPECT_GE(w, prev);
      }
      prev = w;
    }
  }
}

TEST(StickMap, ContinuousSlopeAtTheKnees) {
  // C1: the slope just left and right of the dead-band edge, the rounding knees and
  // phi_max agree (a kink would show as a jump of the one-sided difference quotients).
  const ControlParams p;
  const double live = p.phi_max_rad - p.phi_deadband_rad;
  const double r = p.stick_rounding;
  const double h = 1e-7;
  const double slope_mid = p.omega_max_rad_s / (1.0 - r) / live;
  for (double phi :
       {p.phi_deadband_rad, p.phi_deadband_rad + r * live, p.phi_max_rad - r * live, p.phi_max_rad}) {
    const double left = (stick_to_yaw_rate(phi, p) - stick_to_yaw_rate(phi - h, p)) / h;
    const double right = (stick_to_yaw_rate(phi + h, p) - stick_to_yaw_rate(phi, p)) / h;
    EXPECT_NEAR(left, right, 1e-5 * slope_mid) << "at " << phi;
  }
  EXPECT_NEAR((stick_to_yaw_rate(0.2 + h, p) - stick_to_yaw_rate(0.2, p)) / h, slope_mid, 1e-6);
}

TEST(StickMap, ExactInverseRoundTrips) {
  for (const ControlParams& p : {ControlParams{}, shaped(0.0, 0.5), shaped(0.1, 0.01)}) {
    for (int i = 1; i <= 1000; ++i) {
      const double u = p.omega_max_rad_s * i / 1000.0;
      for (double s : {1.0, -1.0}) {
        const double phi = yaw_rate_to_stick_exact(s * u, p);
        EXPECT_NEAR(stick_to_yaw_rate(phi, p), s * u, 1e-12);
        EXPECT_GT(std::abs(phi), p.phi_deadband_rad);
        EXPECT_LE(std::abs(phi), p.phi_max_rad);
      }
      const double phi = p.phi_deadband_rad + (p.phi_max_rad - p.phi_deadband_rad) * i / 1000.0;
      if (i < 1000) {
        EXPECT_NEAR(yaw_rate_to_stick_exact(stick_to_yaw_rate(phi, p), p), phi, 1e-9);
      }
    }
    EXPECT_DOUBLE_EQ(yaw_rate_to_stick_exact(7.0, p), p.phi_max_rad);
    EXPECT_EQ(yaw_rate_to_stick_exact(0.0, p), 0.0);
  }
}

TEST(StickMap, ExactInverseJumpsAcrossTheDeadBand) {
  // Every tiny |u| is reachable, so the target must leave the dead band at once: the
  // price is a jump of 2 phi_deadband when u changes sign.
  const ControlParams p;
  const double plus = yaw_rate_to_stick_exact(1e-9, p);
  const double minus = yaw_rate_to_stick_exact(-1e-9, p);
  EXPECT_NEAR(plus - minus, 2.0 * p.phi_deadband_rad, 1e-4);
}

TEST(StickMap, GuidanceTargetIsContinuousWithABoundedDeadZone) {
  const ControlParams p;
  const double bridge = p.guidance_bridge_rad_s;
  // Exact outside the bridge.
  for (double u : {bridge, 0.01, 0.2, -0.3, -bridge}) {
    EXPECT_DOUBLE_EQ(yaw_rate_to_stick(u, p), yaw_rate_to_stick_exact(u, p));
  }
  // Inside it: continuous through 0, Lipschitz with the slope of the ramp, round trip
  // off by less than the bridge.
  const double slope = yaw_rate_to_stick_exact(bridge, p) / bridge;
  double prev = yaw_rate_to_stick(-2.0 * bridge, p);
  const double du = bridge / 1000.0;
  double worst = 0.0;
  for (double u = -2.0 * bridge + du; u <= 2.0 * bridge; u += du) {
    const double phi = yaw_rate_to_stick(u, p);
    EXPECT_LE(std::abs(phi - prev), slope * du * (1.0 + 1e-9));
    prev = phi;
    worst = std::max(worst, std::abs(stick_to_yaw_rate(phi, p) - u));
  }
  EXPECT_LE(worst, bridge);
  EXPECT_GT(worst, 0.5 * bridge);  // the dead zone is real; bridge = 0 removes it
  ControlParams exact = p;
  exact.guidance_bridge_rad_s = 0.0;
  EXPECT_DOUBLE_EQ(yaw_rate_to_stick(1e-4, exact), yaw_rate_to_stick_exact(1e-4, exact));
}

}  // namespace
}  // namespace cohelm::control
