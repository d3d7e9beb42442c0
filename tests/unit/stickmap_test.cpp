#include <gtest/gtest.h>

#include <cmath>

#include <limits>
#include <string>
#include "common/stickmap/guidance_range.hpp"
#include "common/stickmap/stick_map.hpp"
#include "common/stickmap/stick_map_check.hpp"

using namespace cohelm::stickmap;

TEST(StickMap, OddMonotoneSaturatingAndInvertible) {
  for (double r : {0.0, 0.2, 0.5}) {
    SCOPED_TRACE(r);
    const StickShape s{0.5, 0.35, 0.02, r};
    EXPECT_EQ(yaw_rate(0.01, s), 0.0);  // dead band
    EXPECT_DOUBLE_EQ(yaw_rate(0.35, s), 0.5);
    EXPECT_DOUBLE_EQ(yaw_rate(1.0, s), 0.5);  // saturates beyond the travel
    double prev = -1.0;
    for (double phi = -0.4; phi <= 0.4; phi += 1e-3) {
      const double h = yaw_rate(phi, s);
      EXPECT_DOUBLE_EQ(yaw_rate(-phi, s), -h);
      EXPECT_GE(h, prev - 1e-15);
      prev = h;
    }
    for (double u = -0.499; u <= 0.499; u += 0.007) {
      if (u == 0.0) continue;
      EXPECT_NEAR(yaw_rate(stick_angle(u, s), s), u, 1e-12);
      EXPECT_GT(std::abs(stick_angle(u, s)), s.phi_deadband_rad);
    }
    EXPECT_EQ(stick_angle(0.0, s), 0.0);
    EXPECT_DOUBLE_EQ(stick_angle(9.0, s), 0.35);
  }
}

TEST(StickMap, RoundingMakesItC1AtTheDeadBandEdge) {
  const StickShape s{0.5, 0.35, 0.02, 0.2};
  const double eps = 1e-7;
  const double slope_at_edge = (yaw_rate(0.02 + eps, s) - yaw_rate(0.02, s)) / eps;
  EXPECT_LT(slope_at_edge, 1e-4);  // starts with zero slope
  const StickShape lin{0.5, 0.35, 0.02, 0.0};
  EXPECT_NEAR((yaw_rate(0.02 + eps, lin) - yaw_rate(0.02, lin)) / eps, 0.5 / 0.33, 1e-4);
}

TEST(GuidanceRange, NamesTheFieldOutOfRange) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(guidance_out_of_range(0.3, 4.0, 0.1, 1.0), "");
  EXPECT_EQ(guidance_out_of_range(-kGuidancePhiMaxRad, 0.0, 0.0, 0.0), "");
  EXPECT_EQ(guidance_out_of_range(3.3, 4.0, 0.1, 1.0), "phi_d_rad");
  EXPECT_EQ(guidance_out_of_range(kNaN, 4.0, 0.1, 1.0), "phi_d_rad");
  EXPECT_EQ(guidance_out_of_range(0.0, -1e-9, 0.1, 1.0), "kp_n_rad");
  EXPECT_EQ(guidance_out_of_range(0.0, 4.0, -1e-9, 1.0), "kd_n_s_rad");
  EXPECT_EQ(guidance_out_of_range(0.0, 4.0, 0.1, 1.0 + 2e-16 * 10), "blend");
  EXPECT_EQ(guidance_out_of_range(0.0, 4.0, 0.1, -1e-300), "blend");
  EXPECT_EQ(guidance_out_of_range(0.0, 4.0, 0.1, kNaN), "blend");
}

TEST(StickMapCheck, EqualMapsHaveNoDifference) {
  const StickShape a{0.5, 0.35, 0.02, 0.2};
  EXPECT_FALSE(first_difference(a, a));
  // The same decimal text parsed twice is the same double.
  const StickShape b{std::stod("0.5"), std::stod("0.35"), std::stod("2e-2"), std::stod("0.20")};
  EXPECT_FALSE(first_difference(a, b));
}

TEST(StickMapCheck, NamesTheFirstDifferingKeyWithBothValues) {
  const StickShape console{0.5, 0.35, 0.02, 0.2};
  StickShape control = console;
  control.rounding = 0.3;
  auto d = first_difference(control, console);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->key, "stick_map.rounding");
  EXPECT_EQ(d->control, 0.3);
  EXPECT_EQ(d->console, 0.2);
  EXPECT_EQ(describe(*d), "stick map differs from control's: stick_map.rounding control 0.3 console 0.2");

  // Each field is compared; the first one in declaration order is named.
  control = console;
  control.phi_deadband_rad = 0.03;
  EXPECT_EQ(first_difference(control, console)->key, "stick_map.phi_deadband_rad");
  control.phi_max_rad = 0.4;
  EXPECT_EQ(first_difference(control, console)->key, "stick_map.phi_max_rad");
  control.omega_max_rad_s = 0.6;
  d = first_difference(control, console);
  EXPECT_EQ(d->key, "stick_map.omega_max_rad_s");
  EXPECT_EQ(describe(*d),
            "stick map differs from control's: stick_map.omega_max_rad_s control 0.6 console 0.5");

  // A difference in the last bit counts; values print so they read back exactly.
  control = console;
  control.phi_max_rad = std::nextafter(0.35, 1.0);
  d = first_difference(control, console);
  ASSERT_TRUE(d);
  EXPECT_EQ(
      describe(*d),
      "stick map differs from control's: stick_map.phi_max_rad control 0.35000000000000003 console 0.35");
}

TEST(StickMapCheck, NanIsADifference) {
  const StickShape console{0.5, 0.35, 0.02, 0.2};
  StickShape control = console;
  control.rounding = std::numeric_limits<double>::quiet_NaN();
  const auto d = first_difference(control, console);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->key, "stick_map.rounding");
  EXPECT_FALSE(first_difference(console, console));
}
