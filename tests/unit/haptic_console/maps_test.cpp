// The two stick maps: lateral h (yaw rate) and longitudinal (speed).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "services/haptic_console/core/speed_map.hpp"
#include "services/haptic_console/core/yaw_map.hpp"

namespace hc = cohelm::haptic_console;

TEST(YawMap, DeadBandTravelAndSaturation) {
  const hc::YawMap h;  // omega_max 0.5 rad/s, phi_max 0.35 rad, dead band 0.02 rad
  EXPECT_EQ(h.omega(0.0), 0.0);
  EXPECT_EQ(h.omega(0.019), 0.0);
  EXPECT_EQ(h.omega(-0.02), 0.0);
  EXPECT_GT(h.omega(0.021), 0.0);
  EXPECT_LT(h.omega(-0.021), 0.0);
  EXPECT_DOUBLE_EQ(h.omega(0.35), 0.5);
  EXPECT_DOUBLE_EQ(h.omega(-0.35), -0.5);
  EXPECT_DOUBLE_EQ(h.omega(0.5), 0.5);  // beyond the travel: clamped
  // Left stick (phi > 0) asks for a counter-clockwise (positive) yaw rate.
  EXPECT_GT(h.omega(0.2), 0.0);
  EXPECT_EQ(h.omega(std::numeric_limits<double>::quiet_NaN()), 0.0);
  EXPECT_EQ(h.phi(std::numeric_limits<double>::infinity()), 0.0);
}

// Also C1 at both ends of the live travel (slope 0 at the dead band and at full travel),
// the shape control's stick map has.
TEST(YawMap, StrictlyMonotoneOddAndC1) {
  const hc::YawMap h;
  const double d = 0.02;
  double prev = h.omega(d);
  double prev_slope = 0.0;
  const double dphi = 1e-5;
  for (double phi = d + dphi; phi <= 0.35; phi += dphi) {
    const double w = h.omega(phi);
    ASSERT_GT(w, prev) << "phi " << phi;
    EXPECT_DOUBLE_EQ(h.omega(-phi), -w);
    // C1: the slope never jumps by more than what the curvature of g allows per step.
    const double slope = (w - prev) / dphi;
    EXPECT_LT(std::abs(slope - prev_slope), 0.01) << "phi " << phi;
    prev = w;
    prev_slope = slope;
  }
  EXPECT_LT(prev_slope, 0.01);  // flat into the saturation
}

TEST(YawMap, InverseRoundTrips) {
  const hc::YawMap h;
  for (double u = -0.5; u <= 0.5; u += 0.001) {
    EXPECT_NEAR(h.omega(h.phi(u)), u, 1e-12) << "u " << u;
  }
  // Tiny yaw rates stay reachable: just outside the dead band, not clamped to 0.
  EXPECT_GT(h.phi(1e-6), 0.02);
  EXPECT_GT(h.omega(h.phi(1e-6)), 0.0);
  EXPECT_EQ(h.phi(0.0), 0.0);
  EXPECT_DOUBLE_EQ(h.phi(5.0), 0.35);
  for (double phi = 0.021; phi <= 0.35; phi += 0.001) {
    EXPECT_NEAR(h.phi(h.omega(phi)), phi, 1e-9) << "phi " << phi;
  }
}

TEST(YawMap, RejectsBadParameters) {
  EXPECT_THROW(hc::YawMap({0.0, 0.35, 0.02, 0.2}), std::invalid_argument);
  EXPECT_THROW(hc::YawMap({0.5, 0.35, 0.2, 0.2}), std::invalid_argument);
  EXPECT_THROW(hc::YawMap({0.5, 0.35, 0.02, 0.6}), std::invalid_argument);
  EXPECT_NO_THROW(hc::YawMap({0.5, 0.35, 0.0, 0.0}));
  // Without rounding h is linear on the live travel.
  const hc::YawMap lin({0.5, 0.35, 0.0, 0.0});
  EXPECT_DOUBLE_EQ(lin.omega(0.175), 0.25);
  EXPECT_DOUBLE_EQ(lin.phi(0.25), 0.175);
}

TEST(SpeedMap, DeadBandLimitsAndExpo) {
  const hc::SpeedMap m;  // dead band 0.05, +0.3 / -0.15 m/s, expo 0.3
  EXPECT_EQ(m.speed(0.0), 0.0);
  EXPECT_EQ(m.speed(0.05), 0.0);
  EXPECT_EQ(m.speed(-0.049), 0.0);
  EXPECT_GT(m.speed(0.051), 0.0);
  EXPECT_DOUBLE_EQ(m.speed(1.0), 0.3);
  EXPECT_DOUBLE_EQ(m.speed(-1.0), -0.15);
  EXPECT_DOUBLE_EQ(m.speed(3.0), 0.3);
  EXPECT_DOUBLE_EQ(m.speed(-3.0), -0.15);
  // Half way through the live range: 0.7 * 0.5 + 0.3 * 0.125 = 0.3875 of full speed.
  EXPECT_NEAR(m.speed(0.05 + 0.5 * 0.95), 0.3 * 0.3875, 1e-12);
  EXPECT_EQ(m.speed(std::numeric_limits<double>::quiet_NaN()), 0.0);
  double prev = m.speed(-1.0);
  for (double x = -1.0 + 1e-3; x <= 1.0; x += 1e-3) {
    const double v = m.speed(x);
    EXPECT_GE(v, prev);
    prev = v;
  }
}

TEST(SpeedMap, InverseRoundTripsAndReverseCanBeDisabled) {
  const hc::SpeedMap m;
  for (double v = -0.15; v <= 0.3; v += 0.0005) {
    EXPECT_NEAR(m.speed(m.stick(v)), v, 1e-12) << "v " << v;
  }
  EXPECT_EQ(m.stick(0.0), 0.0);
  EXPECT_GT(m.stick(1e-5), 0.05);
  EXPECT_DOUBLE_EQ(m.stick(1.0), 1.0);
  const hc::SpeedMap fwd_only({0.05, 0.3, 0.0, 1.0});
  EXPECT_EQ(fwd_only.speed(-1.0), 0.0);
  EXPECT_EQ(fwd_only.stick(-0.1), 0.0);
  // expo 1 (pure cube) still inverts although its slope vanishes at the dead band.
  EXPECT_NEAR(fwd_only.speed(fwd_only.stick(0.001)), 0.001, 1e-12);
  EXPECT_THROW(hc::SpeedMap({0.6, 0.3, 0.1, 0.3}), std::invalid_argument);
  EXPECT_THROW(hc::SpeedMap({0.05, 0.0, 0.1, 0.3}), std::invalid_argument);
}
