#include "services/vehicle_io/core/sim/sim_vehicle.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "services/vehicle_io/core/sim/command_gate.hpp"

using namespace cohelm::vehicle_io::sim;
using cohelm::geometry::kPi;
using cohelm::geometry::Vec2;

namespace {

void run(SimVehicle& v, double seconds, double dt = 0.02) {
  const int n = static_cast<int>(std::lround(seconds / dt));
  for (int i = 0; i < n; ++i) v.step(dt);
}

Vec2 world_velocity(const SimVehicle& v) {
  return cohelm::geometry::rotate({v.body_velocity().u_m_s, v.body_velocity().v_m_s}, v.pose().theta);
}

}  // namespace

TEST(SimVehicle, RejectsTooSlowIntegration) {
  SimVehicleParams p;
  p.integration_rate_hz = 100.0;
  EXPECT_THROW(SimVehicle{p}, std::invalid_argument);
}

TEST(SimVehicle, StepIsSplitIntoFixedSubsteps) {
  SimVehicle a;
  SimVehicle b;
  a.set_setpoint({0.3, 0.1, 0.4});
  b.set_setpoint({0.3, 0.1, 0.4});
  for (int i = 0; i < 50; ++i) a.step(0.02);  // 10 substeps each
  for (int i = 0; i < 500; ++i) b.step(0.002);
  EXPECT_NEAR(a.pose().x, b.pose().x, 1e-12);
  EXPECT_NEAR(a.pose().y, b.pose().y, 1e-12);
  EXPECT_NEAR(a.pose().theta, b.pose().theta, 1e-12);
  EXPECT_NEAR(a.time_s(), 1.0, 1e-12);
  // A step that is not a multiple of 1/500 s is split into equal steps below 2 ms.
  SimVehicle c;
  c.step(0.0037);
  EXPECT_NEAR(c.time_s(), 0.0037, 1e-15);
  c.step(-1.0);
  c.step(std::nan(""));
  EXPECT_NEAR(c.time_s(), 0.0037, 1e-15);
}

TEST(SimVehicle, MovesInTheWorldAsFramesSay) {
  // Heading +y: surging forward moves up the map.
  SimVehicle fwd({}, {0.0, 0.0, 0.5 * kPi});
  fwd.set_setpoint({0.3, 0.0, 0.0});
  run(fwd, 5.0);
  EXPECT_NEAR(fwd.body_velocity().u_m_s, 0.3, 1e-3);
  EXPECT_NEAR(fwd.pose().x, 0.0, 1e-6);
  // 5 s at 0.3 m/s less about 0.15 s of travel lost while rising (measured 1.455 m).
  EXPECT_NEAR(fwd.pose().y, 0.3 * 5.0 - 0.3 * 0.15, 0.01);
  // Heading +x: sway to the left moves +y.
  SimVehicle left;
  left.set_setpoint({0.0, 0.2, 0.0});
  run(left, 3.0);
  EXPECT_GT(left.pose().y, 0.5);
  EXPECT_NEAR(left.pose().x, 0.0, 1e-6);
  // Positive yaw rate turns CCW.
  SimVehicle turn;
  turn.set_setpoint({0.0, 0.0, 0.5});
  run(turn, 2.0);
  EXPECT_GT(turn.pose().theta, 0.8);
}

TEST(SimVehicle, PassiveVehicleDriftsWithTheCurrent) {
  SimVehicleParams p;
  p.current = {0.2, -0.1, 0.0, 30.0, 1};
  SimVehicle v(p, {1.0, 1.0, 0.7});
  v.set_armed(false);
  run(v, 40.0);
  const Vec2 w = world_velocity(v);
  EXPECT_NEAR(w.x, 0.2, 2e-3);
  EXPECT_NEAR(w.y, -0.1, 2e-3);
  // While the water still slides past, the Munk moment turns the hull (measured 0.43 rad);
  // drifting with the water there is no relative flow and the turn stops.
  EXPECT_NEAR(v.body_velocity().r_rad_s, 0.0, 1e-4);
  for (double f : v.thrusts()) EXPECT_EQ(f, 0.0);
}

TEST(SimVehicle, ControllerHoldsPositionVelocityAgainstCurrent) {
  SimVehicleParams p;
  p.current = {0.2, 0.0, 0.0, 30.0, 1};
  SimVehicle v(p, {0.0, 0.0, 0.3});
  v.set_setpoint({});
  run(v, 10.0);
  const Vec2 w = world_velocity(v);
  EXPECT_NEAR(w.x, 0.0, 1e-3);
  EXPECT_NEAR(w.y, 0.0, 1e-3);
  // The thrusters supply the drag of the water passing at 0.2 m/s, per body axis.
  const Vec2 c = cohelm::geometry::rotate({0.2, 0.0}, -v.pose().theta);
  const Tau drag = damping_force(p.hydro, {-c.x, -c.y, 0.0});
  const Tau f = v.thruster_force();
  EXPECT_NEAR(f.x_n, drag.x_n, 1e-6);
  EXPECT_NEAR(f.y_n, drag.y_n, 1e-6);
  EXPECT_GT(std::hypot(f.x_n, f.y_n), 1.0);
}

TEST(SimVehicle, DisarmingSpinsThrustersDown) {
  SimVehicle v;
  v.set_setpoint({0.5, 0.0, 0.0});
  run(v, 2.0);
  EXPECT_GT(v.thrusts()[0], 1.0);
  v.set_armed(false);
  run(v, 0.5);
  for (double f : v.thrusts()) EXPECT_LT(std::abs(f), 1e-2);
  EXPECT_LT(v.body_velocity().u_m_s, 0.5);
  // Re-arming resumes without a jump in thrust (bumpless from the measured velocity).
  v.set_armed(true);
  v.step(0.002);
  EXPECT_LT(v.thrusts()[0], 5.0);
}

TEST(SimVehicle, DeterministicForASeed) {
  SimVehicleParams p;
  p.current = {0.05, 0.02, 0.05, 5.0, 11};
  auto trajectory_end = [](const SimVehicleParams& params) {
    SimVehicle v(params, {0.5, -0.2, 0.1});
    for (int i = 0; i < 500; ++i) {
      v.set_setpoint({0.3 * std::sin(0.01 * i), 0.1, 0.2 * std::cos(0.02 * i)});
      v.step(0.02);
    }
    return v.pose();
  };
  const auto a = trajectory_end(p);
  const auto b = trajectory_end(p);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.theta, b.theta);
  SimVehicleParams q = p;
  q.current.seed = 12;
  const auto c = trajectory_end(q);
  EXPECT_GT(std::hypot(a.x - c.x, a.y - c.y), 1e-3);
}

TEST(SimVehicle, GateTimeoutStopsTheVehicle) {
  // The node's loop in miniature: commands at 50 Hz until 3 s, then silence.
  CommandGate gate;
  SimVehicle v;
  for (int i = 0; i < 500 * 6; ++i) {
    const double t = 0.002 * i;
    if (t < 3.0 && i % 10 == 0) gate.submit({0.4, 0.0, 0.0}, t);
    v.set_setpoint(gate.update(t).setpoint);
    v.step(0.002);
  }
  EXPECT_LT(std::abs(v.body_velocity().u_m_s), 0.01);
  EXPECT_GT(v.pose().x, 0.8);
}
