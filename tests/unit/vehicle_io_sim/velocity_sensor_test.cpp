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
