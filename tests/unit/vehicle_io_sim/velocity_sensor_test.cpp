// Issue 15: the onboard controller's velocity sensor. With the ideal sensor it cancels
// any current; with none (a stock BlueROV2) the current pushes the vehicle and the
// estimate does not see it; a DVL measures the ground velocity and the controller holds
// the vehicle against the current again.
#include "services/vehicle_io/core/sim/velocity_sensor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "services/vehicle_io/core/sim/sim_vehicle.hpp"

using namespace cohelm::vehicle_io::sim;

namespace {

struct Drift {
  double true_sway_m_s;  // mean true body sway velocity over the last 10 s
  double est_sway_m_s;   // mean estimated sway over the same
  double max_est_err_m_s;
};

// 20 s straight ahead at 0.2 m/s, heading +x, in a cross current along +y.
Drift drive(VelocitySensorKind kind, double current_y_m_s) {
  SimVehicleParams p;
  p.velocity_sensor.kind = kind;
  p.current.mean_y_m_s = current_y_m_s;
  SimVehicle v(p, {0.0, 0.0, 0.0});
  v.set_setpoint({0.2, 0.0, 0.0});
  Drift d{0.0, 0.0, 0.0};
  int n = 0;
  for (int i = 0; i < 1000; ++i) {
    v.step(0.02);
    if (i >= 500) {
      d.true_sway_m_s += v.body_velocity().v_m_s;
      d.est_sway_m_s += v.velocity_estimate().v_m_s;
      ++n;
      d.max_est_err_m_s =
          std::max(d.max_est_err_m_s, std::abs(v.velocity_estimate().u_m_s - v.body_velocity().u_m_s));
    }
  }
  d.true_sway_m_s /= n;
  d.est_sway_m_s /= n;
  std::printf("%s, current %.2f m/s: true sway %.4f m/s, estimated %.4f m/s, largest surge error %.4f m/s\n",
              to_string(kind), current_y_m_s, d.true_sway_m_s, d.est_sway_m_s, d.max_est_err_m_s);
  return d;
}

}  // namespace

TEST(VelocitySensor, IdealCancelsTheCurrentAndReportsTheTruth) {
  const Drift d = drive(VelocitySensorKind::kIdeal, 0.1);
  EXPECT_LT(std::abs(d.true_sway_m_s), 0.002);
  EXPECT_EQ(d.max_est_err_m_s, 0.0);
}

TEST(VelocitySensor, NoneIsPushedByTheCurrentWithoutSeeingIt) {
  const Drift calm = drive(VelocitySensorKind::kNone, 0.0);
  EXPECT_LT(std::abs(calm.true_sway_m_s), 0.02);  // feed-forward with an exact hull model
  const Drift d = drive(VelocitySensorKind::kNone, 0.1);
  // Pushed at nearly the current's speed; the estimate stays near zero (blind to it).
  EXPECT_GT(d.true_sway_m_s, 0.07);
  EXPECT_LT(std::abs(d.est_sway_m_s), 0.03);
}

TEST(VelocitySensor, DvlHoldsTheVehicleAgainstTheCurrent) {
  const Drift d = drive(VelocitySensorKind::kDvl, 0.1);
  EXPECT_LT(std::abs(d.true_sway_m_s), 0.01);
  EXPECT_LT(std::abs(d.est_sway_m_s - d.true_sway_m_s), 0.01);
  EXPECT_LT(d.max_est_err_m_s, 0.03);
}

TEST(VelocitySensor, DvlFixesAtItsRateWithDropouts) {
  VelocitySensorParams p;
  p.kind = VelocitySensorKind::kDvl;
  p.dvl_dropout_prob = 0.2;
  VelocityEstimator e(p, HydroParams{});
  for (int i = 0; i < 50000; ++i) e.step(0.002, {0.1, 0.0, 0.0}, {0.1, 0.0, 0.0}, {});
  // 100 s at 8 Hz = 800 fixes, a fifth of them lost.
  EXPECT_EQ(e.dvl_fixes() + e.dvl_dropouts(), 800u);
  EXPECT_NEAR(static_cast<double>(e.dvl_dropouts()) / 800.0, 0.2, 0.05);
  EXPECT_NEAR(e.estimate().u_m_s, 0.1 + p.dvl_bias_m_s, 0.02);
}

TEST(VelocitySensor, ParsesNamesAndRejectsBadParameters) {
  VelocitySensorKind k{};
  EXPECT_TRUE(parse_velocity_sensor("dvl", k));
  EXPECT_EQ(k, VelocitySensorKind::kDvl);
  EXPECT_TRUE(parse_velocity_sensor("none", k));
  EXPECT_EQ(k, VelocitySensorKind::kNone);
  EXPECT_FALSE(parse_velocity_sensor("perfect", k));
  VelocitySensorParams p;
  p.dvl_rate_hz = 0.0;
  EXPECT_THROW(VelocityEstimator(p, HydroParams{}), std::invalid_argument);
  p = {};
  p.dvl_gain = 0.0;
  EXPECT_THROW(VelocityEstimator(p, HydroParams{}), std::invalid_argument);
  p = {};
  p.model_time_s = 0.0;
  EXPECT_THROW(VelocityEstimator(p, HydroParams{}), std::invalid_argument);
}

namespace {

struct AfterFailsafe {
  double max_thrust_n_after_1s;  // largest |thruster force| of any thruster from 1 s after the failsafe
  double speed_at_3s_m_s;        // true ground speed 3 s after the failsafe
  double creep_m;                // distance travelled from 6 s to 9 s after the failsafe
  double rest_creep_m;           // distance travelled in 13 s of failsafe from the start at rest
  bool speed_never_rose;         // true ground speed non-increasing from 0.5 s after the failsafe
};

// 5 s at 0.2 m/s forward, then the failsafe (zero setpoint) for 9 s; and 13 s of failsafe
// from the start at rest (before the fix, `none` braked there on an estimate whose
// accelerometer bias pushed it at ~1 cm/s).
AfterFailsafe failsafe_run(VelocitySensorKind kind) {
  SimVehicleParams p;
  p.velocity_sensor.kind = kind;
  AfterFailsafe out{0.0, 0.0, 0.0, 0.0, true};
  auto speed = [](const SimVehicle& v) {
    return std::hypot(v.body_velocity().u_m_s, v.body_velocity().v_m_s);
  };
  {
    SimVehicle v(p, {0.0, 0.0, 0.0});
    v.set_setpoint({0.2, 0.0, 0.0});
    for (int i = 0; i < 250; ++i) v.step(0.02);
    v.set_setpoint({0.0, 0.0, 0.0});
    v.set_failsafe(true);
    double last = speed(v);
    cohelm::geometry::Pose2 at6{};
    for (int i = 1; i <= 450; ++i) {
      v.step(0.02);
      const double t = 0.02 * i;
      if (t > 1.0)
        for (double f : v.thrusts())
          out.max_thrust_n_after_1s = std::max(out.max_thrust_n_after_1s, std::abs(f));
      if (t > 0.5 && speed(v) > last + 1e-12) out.speed_never_rose = false;
      last = speed(v);
      if (i == 150) out.speed_at_3s_m_s = speed(v);
      if (i == 300) at6 = v.pose();
    }
    out.creep_m = std::hypot(v.pose().x - at6.x, v.pose().y - at6.y);
  }
  {
    SimVehicle v(p, {0.0, 0.0, 0.0});
    v.set_failsafe(true);
    const cohelm::geometry::Pose2 at0 = v.pose();
    for (int i = 0; i < 650; ++i) v.step(0.02);
    out.rest_creep_m = std::hypot(v.pose().x - at0.x, v.pose().y - at0.y);
  }
  std::printf(
      "%s failsafe: thrust after 1 s <= %.2e N, speed 3 s after %.4f m/s, travelled %.4f m from 6 to 9 s, "
      "%.5f m in 13 s from rest\n",
      to_string(kind), out.max_thrust_n_after_1s, out.speed_at_3s_m_s, out.creep_m, out.rest_creep_m);
  return out;
}

}  // namespace

TEST(VelocitySensor, FailsafeWithoutVelocitySensorCutsTheThrustInsteadOfBrakingOnAnEstimate) {
  SimVehicleParams p;
  p.velocity_sensor.kind = VelocitySensorKind::kNone;
  SimVehicle v(p, {0.0, 0.0, 0.0});
  v.set_setpoint({0.2, 0.0, 0.0});
  for (int i = 0; i < 100; ++i) v.step(0.02);
  EXPECT_TRUE(v.thrust_enabled());
  v.set_setpoint({});
  v.set_failsafe(true);
  EXPECT_TRUE(v.armed()) << "the failsafe never disarms";
  EXPECT_FALSE(v.thrust_enabled());
  v.step(0.02);
  for (double c : v.allocation().thrust_n) EXPECT_EQ(c, 0.0) << "zero thrust commands at once";

  const AfterFailsafe none = failsafe_run(VelocitySensorKind::kNone);
  EXPECT_LT(none.max_thrust_n_after_1s, 1e-3) << "the thrusters spin down with their 0.08 s lag";
  EXPECT_TRUE(none.speed_never_rose) << "a passive hull in still water only slows down";
  EXPECT_LT(none.speed_at_3s_m_s, 0.2 * 0.5);
  EXPECT_EQ(none.rest_creep_m, 0.0) << "no thrust, no current: it does not move at all";
}

TEST(VelocitySensor, FailsafeWithAMeasuredVelocityBrakesToZeroAndHoldsIt) {
  for (VelocitySensorKind kind : {VelocitySensorKind::kIdeal, VelocitySensorKind::kDvl}) {
    SimVehicleParams p;
    p.velocity_sensor.kind = kind;
    SimVehicle v(p, {0.0, 0.0, 0.0});
    v.set_setpoint({0.2, 0.0, 0.0});
    for (int i = 0; i < 100; ++i) v.step(0.02);
    v.set_setpoint({});
    v.set_failsafe(true);
    EXPECT_TRUE(v.thrust_enabled()) << to_string(kind) << ": it brakes";
    const AfterFailsafe r = failsafe_run(kind);
    // Braking is faster than coasting: far below the passive hull's 0.067 m/s 3 s after.
    // ideal holds exactly zero; the DVL's error (fix bias 2 mm/s, noise 5 mm/s, dropouts,
    // the accelerometer bias between fixes) is what remains: measured 8.2 mm/s, 2.3 cm
    // from 6 to 9 s, 6.8 cm in 13 s from rest (5 mm/s).
    const bool ideal = kind == VelocitySensorKind::kIdeal;
    EXPECT_LT(r.speed_at_3s_m_s, ideal ? 1e-4 : 0.015) << to_string(kind);
    EXPECT_LT(r.creep_m, ideal ? 1e-4 : 0.04) << to_string(kind);
    EXPECT_LT(r.rest_creep_m, ideal ? 1e-4 : 0.12) << to_string(kind);
  }
}
