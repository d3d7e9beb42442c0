#include "services/vehicle_io/core/sim/command_gate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace cohelm::vehicle_io::sim;

namespace {

constexpr double kStep = 0.002;      // control step, 500 Hz
constexpr double kCmdPeriod = 0.02;  // commands at 50 Hz

void expect_zero(const GateOutput& o) {
  EXPECT_EQ(o.setpoint.u_m_s, 0.0);
  EXPECT_EQ(o.setpoint.v_m_s, 0.0);
  EXPECT_EQ(o.setpoint.r_rad_s, 0.0);
}

// Feeds commands at 50 Hz over [t0, t1) and runs the gate at 500 Hz until t_end; returns
// the first time of failsafe after t1 (or -1).
double run(CommandGate& g, const BodyVelocity& cmd, double t0, double t1, double t_end, double* last_rx) {
  double next_cmd = t0;
  double first_failsafe = -1.0;
  for (long i = std::lround(t0 / kStep); static_cast<double>(i) * kStep < t_end; ++i) {
    const double t = static_cast<double>(i) * kStep;
    if (t >= next_cmd - 1e-12 && t < t1) {
      EXPECT_EQ(g.submit(cmd, t), CommandVerdict::kAccepted);
      *last_rx = t;
      next_cmd += kCmdPeriod;
    }
    const GateOutput o = g.update(t);
    if (t >= t1 && o.failsafe && first_failsafe < 0.0) first_failsafe = t;
  }
  return first_failsafe;
}

}  // namespace

static_assert(static_cast<int>(FailsafeReason::kNone) == 0 &&
                  static_cast<int>(FailsafeReason::kNoCommand) == 1 &&
                  static_cast<int>(FailsafeReason::kCommandTimeout) == 2 &&
                  static_cast<int>(FailsafeReason::kWriterLost) == 3 &&
                  static_cast<int>(FailsafeReason::kDisarmed) == 4,
              "values of idl/vehicle.idl FailsafeReason");

TEST(CommandGate, NoCommandAtStart) {
  CommandGate g;
  const GateOutput o = g.update(0.0);
  EXPECT_TRUE(o.failsafe);
  EXPECT_EQ(o.reason, FailsafeReason::kNoCommand);
  expect_zero(o);
  EXPECT_STREQ(to_string(o.reason), "no_command");
}

TEST(CommandGate, TimeoutZeroesWithinTimeoutPlusOneStep) {
  CommandGate g;
  const double timeout = CommandGateParams{}.timeout_s;  // 0.25 s
  double last_rx = 0.0;
  const double first = run(g, {0.3, 0.1, 0.2}, 0.0, 2.0, 3.0, &last_rx);
  ASSERT_GT(first, 0.0);
  EXPECT_GT(first, last_rx + timeout);
  EXPECT_LE(first, last_rx + timeout + kStep + 1e-9);
  const GateOutput o = g.update(first);
  EXPECT_EQ(o.reason, FailsafeReason::kCommandTimeout);
  expect_zero(o);
  // Just before the timeout the command was still applied in full.
  CommandGate k;
  for (int i = 0; i <= 100; ++i) k.submit({0.3, 0.0, 0.0}, 0.02 * i);  // fresh up to 2 s
  for (int i = 0; i <= 1000; ++i) k.update(0.002 * i);
  const GateOutput fresh = k.update(2.0 + timeout - 1e-6);
  EXPECT_FALSE(fresh.failsafe);
  EXPECT_NEAR(fresh.setpoint.u_m_s, 0.3, 1e-12);
}

TEST(CommandGate, InvalidCommandsAreDroppedAndCounted) {
  CommandGate g;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(g.submit({0.2, 0.0, 0.0}, 1.0), CommandVerdict::kAccepted);
  EXPECT_EQ(g.submit({nan, 0.0, 0.0}, 1.01), CommandVerdict::kNonFinite);
  EXPECT_EQ(g.submit({0.0, inf, 0.0}, 1.02), CommandVerdict::kNonFinite);
  EXPECT_EQ(g.submit({0.0, 0.0, 0.1}, nan), CommandVerdict::kNonFinite);
  EXPECT_EQ(g.submit({1e9, 0.0, 0.0}, 1.03), CommandVerdict::kOutOfRange);
  EXPECT_EQ(g.submit({1.6, 0.0, 0.0}, 1.03), CommandVerdict::kOutOfRange);    // max 1.5 m/s
  EXPECT_EQ(g.submit({0.0, -1.01, 0.0}, 1.03), CommandVerdict::kOutOfRange);  // max 1 m/s
  EXPECT_EQ(g.submit({0.0, 0.0, 1.6}, 1.03), CommandVerdict::kOutOfRange);    // max 1.5 rad/s
  EXPECT_EQ(g.submit({0.1, 0.0, 0.0}, 0.5), CommandVerdict::kStale);
  EXPECT_EQ(g.commands_applied(), 1u);
  EXPECT_EQ(g.commands_dropped(), 8u);
  // The limits themselves are accepted.
  EXPECT_EQ(g.submit({-1.5, 1.0, -1.5}, 1.04), CommandVerdict::kAccepted);
  EXPECT_EQ(g.submit({0.2, 0.0, 0.0}, 1.05), CommandVerdict::kAccepted);
  // Nothing dropped ever reached the output: only the last valid command, ramped.
  for (double t = 1.05; t < 3.0; t += kStep) {
    const GateOutput o = g.update(t);
    ASSERT_TRUE(std::isfinite(o.setpoint.u_m_s));
    ASSERT_LE(o.setpoint.u_m_s, 0.2 + 1e-12);
  }
}

TEST(CommandGate, DroppedCommandsDoNotRefreshTheTimeout) {
  CommandGate g;
  g.submit({0.2, 0.0, 0.0}, 0.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double t = 0.0; t < 1.0; t += kCmdPeriod) g.submit({nan, 0.0, 0.0}, t);
  const GateOutput o = g.update(0.31);
  EXPECT_TRUE(o.failsafe);
  EXPECT_EQ(o.reason, FailsafeReason::kCommandTimeout);
}

TEST(CommandGate, RampedResumeAfterTimeout) {
  CommandGateParams p;
  p.ramp_time_s = 1.0;
  CommandGate g(p);
  double last_rx = 0.0;
  run(g, {0.4, -0.2, 0.6}, 0.0, 2.0, 2.5, &last_rx);  // ends in timeout
  ASSERT_TRUE(g.update(2.5).failsafe);
  // Fresh commands return at t = 3 s.
  double prev_u = 0.0;
  double resumed_at = -1.0;
  double next_cmd = 3.0;
  for (long i = std::lround(3.0 / kStep); static_cast<double>(i) * kStep < 5.0; ++i) {
    const double t = static_cast<double>(i) * kStep;
    if (t >= next_cmd - 1e-12) {
      g.submit({0.4, -0.2, 0.6}, t);
      next_cmd += kCmdPeriod;
    }
    const GateOutput o = g.update(t);
    ASSERT_FALSE(o.failsafe) << t;
    if (resumed_at < 0.0) resumed_at = t;
    const double expected_ramp = std::min(1.0, (t - resumed_at) / 1.0);
    EXPECT_NEAR(o.ramp, expected_ramp, 1e-9);
    EXPECT_NEAR(o.setpoint.u_m_s, 0.4 * expected_ramp, 1e-9);
    EXPECT_NEAR(o.setpoint.v_m_s, -0.2 * expected_ramp, 1e-9);
    EXPECT_NEAR(o.setpoint.r_rad_s, 0.6 * expected_ramp, 1e-9);
    // Rate limited: no step larger than the ramp's slope times one control step.
    EXPECT_LE(o.setpoint.u_m_s - prev_u, 0.4 * kStep / 1.0 + 1e-9);
    prev_u = o.setpoint.u_m_s;
  }
  EXPECT_NEAR(prev_u, 0.4, 1e-12);
  EXPECT_NEAR(resumed_at, 3.0, 1e-9);
}

TEST(CommandGate, FirstCommandIsRampedToo) {
  CommandGate g;
  g.submit({0.5, 0.0, 0.0}, 0.0);
  EXPECT_NEAR(g.update(0.0).setpoint.u_m_s, 0.0, 1e-12);
  g.submit({0.5, 0.0, 0.0}, 0.2);
  EXPECT_NEAR(g.update(0.25).setpoint.u_m_s, 0.5 * 0.25, 1e-12);
}

TEST(CommandGate, ZeroRampTimeResumesAtOnce) {
  CommandGateParams p;
  p.ramp_time_s = 0.0;
  CommandGate g(p);
  g.submit({0.5, 0.0, 0.0}, 0.0);
  EXPECT_NEAR(g.update(0.0).setpoint.u_m_s, 0.5, 1e-12);
}

TEST(CommandGate, WriterLostAndDisarmed) {
  CommandGate g;
  g.submit({0.3, 0.0, 0.0}, 0.0);
  g.update(0.0);
  g.set_writer_alive(false);
  g.submit({0.3, 0.0, 0.0}, 0.1);  // even a fresh sample does not override the lost writer
  GateOutput o = g.update(0.1);
  EXPECT_TRUE(o.failsafe);
  EXPECT_EQ(o.reason, FailsafeReason::kWriterLost);
  expect_zero(o);
  g.set_armed(false);  // disarmed takes precedence
  o = g.update(0.12);
  EXPECT_EQ(o.reason, FailsafeReason::kDisarmed);
  EXPECT_STREQ(to_string(o.reason), "disarmed");
  g.set_armed(true);
  g.set_writer_alive(true);
  g.submit({0.3, 0.0, 0.0}, 0.2);
  o = g.update(0.2);
  EXPECT_FALSE(o.failsafe);
  EXPECT_EQ(o.reason, FailsafeReason::kNone);
  EXPECT_EQ(o.ramp, 0.0);  // resumes ramped
  EXPECT_NEAR(g.update(0.3).setpoint.u_m_s, 0.03, 1e-12);
}

TEST(CommandGate, StartsDisarmedWhenConfigured) {
  CommandGateParams p;
  p.armed_at_start = false;
  CommandGate g(p);
  g.submit({0.3, 0.0, 0.0}, 0.0);
  EXPECT_EQ(g.update(0.0).reason, FailsafeReason::kDisarmed);
}

TEST(CommandGate, NonFiniteNowIsATimeout) {
  CommandGate g;
  g.submit({0.3, 0.0, 0.0}, 0.0);
  const GateOutput o = g.update(std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(o.failsafe);
  EXPECT_EQ(o.reason, FailsafeReason::kCommandTimeout);
  expect_zero(o);
}
