#include "services/vehicle_io/core/sim/thrusters.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

using namespace cohelm::vehicle_io::sim;

namespace {

void expect_within_limits(const Thrusts& t) {
  for (double f : t) {
    EXPECT_LE(f, 40.0 + 1e-12);
    EXPECT_GE(f, -30.0 - 1e-12);
  }
}

}  // namespace

TEST(ThrustAllocator, DefaultLayoutYawArm) {
  const ThrustAllocator a;
  // One unit of thrust on each thruster: the yaw moment is the arm, 0.189 m.
  for (std::size_t i = 0; i < kThrusterCount; ++i) {
    Thrusts t{};
    t[i] = 1.0;
    const Tau f = a.force(t);
    EXPECT_NEAR(std::abs(f.n_nm), (0.156 + 0.111) / std::sqrt(2.0), 1e-12) << i;
    EXPECT_NEAR(f.x_n, std::sqrt(0.5), 1e-12) << i;  // all four push forward
  }
}

TEST(ThrustAllocator, UnsaturatedIsExactAndMinimumNorm) {
  const ThrustAllocator a;
  // Pure surge: all four thrusters equal (the minimum-norm solution).
  const Allocation s = a.allocate({28.0, 0.0, 0.0});
  EXPECT_FALSE(s.saturated);
  for (double f : s.thrust_n) EXPECT_NEAR(f, 28.0 / (4.0 * std::sqrt(0.5)), 1e-12);
  // Random demands well inside the authority are met exactly.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> fx(-40.0, 40.0), fy(-30.0, 30.0), fn(-4.0, 4.0);
  for (int i = 0; i < 200; ++i) {
    const Tau d{fx(rng), fy(rng), fn(rng)};
    const Allocation al = a.allocate(d);
    ASSERT_FALSE(al.saturated) << i;
    EXPECT_NEAR(al.achieved.x_n, d.x_n, 1e-9);
    EXPECT_NEAR(al.achieved.y_n, d.y_n, 1e-9);
    EXPECT_NEAR(al.achieved.n_nm, d.n_nm, 1e-9);
    expect_within_limits(al.thrust_n);
  }
}

TEST(ThrustAllocator, SurgeSaturationKeepsYawMoment) {
  const ThrustAllocator a;
  const Tau d{250.0, 0.0, 6.0};
  const Allocation al = a.allocate(d);
  EXPECT_TRUE(al.saturated);
  EXPECT_DOUBLE_EQ(al.yaw_scale, 1.0);
  EXPECT_NEAR(al.achieved.n_nm, 6.0, 1e-9);
  EXPECT_NEAR(al.achieved.y_n, 0.0, 1e-9);
  EXPECT_GT(al.achieved.x_n, 60.0);
  EXPECT_LT(al.achieved.x_n, 250.0);
  expect_within_limits(al.thrust_n);
  // Some thruster is at its forward limit: the translation took all that was left.
  EXPECT_NEAR(*std::max_element(al.thrust_n.begin(), al.thrust_n.end()), 40.0, 1e-9);
  // The yaw part puts +-N/(4 arm) = 7.95 N on the thrusters; the equal surge share fills
  // the forward-pushing pair up to 40 N: X = 4 (40 - 7.95) cos 45 deg = 90.7 N.
  const double arm = (0.156 + 0.111) / std::sqrt(2.0);
  EXPECT_NEAR(al.achieved.x_n, 4.0 * (40.0 - 6.0 / (4.0 * arm)) * std::sqrt(0.5), 1e-9);

  // Clipping the pseudo-inverse per thruster instead would lose most of the yaw moment.
  Thrusts naive{};
  const Allocation unsat_yaw = a.allocate({0.0, 0.0, 6.0});
  const Allocation unsat_x = a.allocate({250.0 / 4.0, 0.0, 0.0});
  for (std::size_t i = 0; i < kThrusterCount; ++i) {
    naive[i] = std::clamp(unsat_yaw.thrust_n[i] + 4.0 * unsat_x.thrust_n[i], -30.0, 40.0);
  }
  EXPECT_LT(a.force(naive).n_nm, 0.5 * 6.0);
}

TEST(ThrustAllocator, TranslationDirectionIsKept) {
  const ThrustAllocator a;
  const Allocation al = a.allocate({150.0, 50.0, -3.0});
  EXPECT_TRUE(al.saturated);
  EXPECT_NEAR(al.achieved.n_nm, -3.0, 1e-9);
  EXPECT_NEAR(al.achieved.y_n / al.achieved.x_n, 50.0 / 150.0, 1e-9);
  EXPECT_NEAR(al.translation_scale, al.achieved.x_n / 150.0, 1e-12);
  expect_within_limits(al.thrust_n);
}

TEST(ThrustAllocator, YawBeyondAuthorityIsScaled) {
  const ThrustAllocator a;
  const Allocation al = a.allocate({50.0, 0.0, 100.0});
  EXPECT_LT(al.yaw_scale, 1.0);
  // Two thrusters push back at their 30 N reverse limit, two forward at 30 N: 4 * 30 * arm.
  EXPECT_NEAR(al.achieved.n_nm, 4.0 * 30.0 * (0.156 + 0.111) / std::sqrt(2.0), 1e-9);
  // The forward-pushing pair sits at +30 N: 10 N of headroom each is left for surge.
  EXPECT_NEAR(al.achieved.x_n, 4.0 * 10.0 * std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(al.translation_scale, al.achieved.x_n / 50.0, 1e-12);
  expect_within_limits(al.thrust_n);
}

TEST(ThrustAllocator, NonFiniteDemandGivesZeroThrust) {
  const ThrustAllocator a;
  const Allocation al = a.allocate({std::numeric_limits<double>::quiet_NaN(), 0.0, 1.0});
  EXPECT_TRUE(al.saturated);
  for (double f : al.thrust_n) EXPECT_EQ(f, 0.0);
}

TEST(ThrustAllocator, RejectsDegenerateLayout) {
  ThrusterParams p;
  for (ThrusterSpec& t : p.layout) t = {0.2, 0.0, 0.0, 40.0, 30.0};  // all push forward on the centreline
  EXPECT_THROW(ThrustAllocator{p}, std::invalid_argument);
  ThrusterParams q;
  q.layout[2].max_reverse_n = 0.0;
  EXPECT_THROW(ThrustAllocator{q}, std::invalid_argument);
}

TEST(ThrusterBank, FirstOrderLagTimeConstant) {
  ThrusterParams p;
  p.time_constant_s = 0.08;
  ThrusterBank bank(p);
  const double dt = 0.002;
  double t63 = -1.0;
  for (int i = 1; i <= 200; ++i) {
    bank.step({20.0, -10.0, 0.0, 5.0}, dt);
    if (t63 < 0.0 && bank.thrust()[0] >= 20.0 * (1.0 - std::exp(-1.0))) t63 = i * dt;
    if (i == 40) {  // 0.08 s
      EXPECT_NEAR(bank.thrust()[0], 20.0 * (1.0 - std::exp(-1.0)), 1e-9);
      EXPECT_NEAR(bank.thrust()[1], -10.0 * (1.0 - std::exp(-1.0)), 1e-9);
    }
  }
  EXPECT_NEAR(t63, 0.08, dt);
  EXPECT_NEAR(bank.thrust()[3], 5.0, 5.0 * std::exp(-5.0));
}

TEST(ThrusterBank, CommandsAreClampedAndNaNIsZero) {
  ThrusterBank bank;
  for (int i = 0; i < 2000; ++i) {
    bank.step({100.0, -100.0, std::numeric_limits<double>::quiet_NaN(), 10.0}, 0.002);
  }
  EXPECT_NEAR(bank.thrust()[0], 40.0, 1e-9);
  EXPECT_NEAR(bank.thrust()[1], -30.0, 1e-9);
  EXPECT_EQ(bank.thrust()[2], 0.0);
}
