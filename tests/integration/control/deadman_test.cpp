// The dead man of the real control process: operator input that stops (the writer stays
// alive) or whose writer process is killed with SIGKILL zeroes the velocity command
// within the operator timeout plus one cycle, and not before the timeout minus a cycle.
#include <gtest/gtest.h>
#include <signal.h>

#include <cstdio>

#include "tests/integration/control/control_bus.hpp"

using namespace cohelm::testing;

namespace {

constexpr double kPeriodS = 0.02;  // control.rate_hz 50
// DDS delivery on loopback plus the watcher's wake-up: measured 1-4 ms on an idle machine;
// the rest is room for two shared cores under a parallel build.
constexpr double kTransportS = 0.03;
// Lateness of the node's and the test's wake-ups, for the lower bounds.
constexpr double kJitterS = 0.01;

bool is_zero(const CommandMsg& c) { return c.v_xi_m_s == 0.0 && c.v_eta_m_s == 0.0 && c.omega_rad_s == 0.0; }

// The first zero command taken after t_s, and the last non-zero one before it.
struct Edge {
  double first_zero_s{-1.0};
  double last_moving_s{-1.0};
};
Edge zero_edge(ControlBus& bus, double t_s) {
  Edge e;
  for (const auto& c : bus.commands_since(t_s)) {
    if (is_zero(c.msg)) {
      e.first_zero_s = c.t_s;
      break;
    }
    e.last_moving_s = c.t_s;
  }
  return e;
}

}  // namespace

TEST(ControlDeadman, StaleOperatorInputZeroesTheCommandWithinTheTimeout) {
  // A timeout other than the default shows that the key reaches the core.
  constexpr double kTimeoutS = 0.3;
  auto control = start_control({"timeouts.operator_timeout_s=0.3"});
  ControlBus bus;
  bus.feed_vehicle(true);
  bus.feed_operator(operator_input(0.2, 0.1));
  ASSERT_TRUE(bus.wait_until(
      [](const CommandMsg& c, const StatusMsg&, const GuidanceMsg&) { return c.v_xi_m_s == 0.2; }, 10.0))
      << "no moving command";
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto moving = bus.last_command();
  ASSERT_TRUE(moving);
  EXPECT_GT(moving->msg.omega_rad_s, 0.0) << "phi_y 0.1 rad to the left turns left";
  EXPECT_EQ(moving->msg.depth_m, -1.0) << "no depth setpoint configured: hold";

  // The writer stays alive but stops writing: only the timeout can fire.
  bus.feed_operator(std::nullopt);
  std::this_thread::sleep_for(std::chrono::milliseconds(30));  // the feeder's last tick is over
  const double t_last = bus.last_operator_write_s();
  ASSERT_TRUE(bus.wait_until(
      [](const CommandMsg& c, const StatusMsg&, const GuidanceMsg&) { return is_zero(c); }, 2.0, t_last));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const Edge e = zero_edge(bus, t_last);
  ASSERT_GT(e.first_zero_s, 0.0);
  std::printf("operator input stopped: zero command %.1f ms after the last sample (timeout %.0f ms)\n",
              (e.first_zero_s - t_last) * 1e3, kTimeoutS * 1e3);
  EXPECT_LE(e.first_zero_s - t_last, kTimeoutS + kPeriodS + kTransportS);
  // Not early either. The node dates a sample by the drain before the one that took it,
  // so it may see a sample up to one cycle older than it is (never younger).
  EXPECT_GE(e.first_zero_s - t_last, kTimeoutS - kPeriodS - kJitterS);
  EXPECT_GE(e.last_moving_s - t_last, kTimeoutS - 2.0 * kPeriodS - kJitterS);
  for (const auto& c : bus.commands_since(e.first_zero_s))
    ASSERT_TRUE(is_zero(c.msg)) << "the dead man must hold";
  const auto st = bus.last_status();
  ASSERT_TRUE(st);
  EXPECT_EQ(st->msg.reason, cohelm_control_ASSIST_DEADMAN);
  EXPECT_EQ(st->msg.speed_m_s, 0.0);

  // Fresh input brings the command back.
  bus.feed_operator(operator_input(0.15, 0.0));
  EXPECT_TRUE(bus.wait_until(
      [](const CommandMsg& c, const StatusMsg& s, const GuidanceMsg&) {
        return c.v_xi_m_s == 0.15 && s.reason == cohelm_control_ASSIST_MANUAL_MODE;
      },
      2.0));
  EXPECT_EQ(control->stop(), 0);
}

TEST(ControlDeadman, SigkillOfTheOperatorWriterZeroesTheCommandWithinTheTimeout) {
  constexpr double kTimeoutS = 0.2;  // the default
  auto control = start_control({});
  ControlBus bus;  // only listens here
  Process pub("operator", {bin("cohelm-topic"), "pub", "operator/input", "--json",
                           R"({"speed_m_s": 0.25, "phi_y_rad": -0.2, "stick_x": 0.6, "device_ok": true})",
                           "--rate", "100", "--count", "100000", "--wait-match", "10"});
  ASSERT_TRUE(bus.wait_until(
      [](const CommandMsg& c, const StatusMsg&, const GuidanceMsg&) { return c.v_xi_m_s == 0.25; }, 10.0))
      << "no moving command from the cohelm-topic writer";
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto moving = bus.last_command();
  ASSERT_TRUE(moving);
  EXPECT_LT(moving->msg.omega_rad_s, 0.0) << "phi_y -0.2 rad (right) turns right";

  pub.signal(SIGKILL);
  const double t_kill = now_s();
  ASSERT_TRUE(bus.wait_until(
      [](const CommandMsg& c, const StatusMsg&, const GuidanceMsg&) { return is_zero(c); }, 2.0, t_kill));
  const Edge e = zero_edge(bus, t_kill);
  ASSERT_GT(e.first_zero_s, 0.0);
  std::printf("operator writer SIGKILLed: zero command %.1f ms later (timeout %.0f ms)\n",
              (e.first_zero_s - t_kill) * 1e3, kTimeoutS * 1e3);
  EXPECT_LE(e.first_zero_s - t_kill, kTimeoutS + kPeriodS + kTransportS);
  // Liveliness expires after the lease (0.5 s): the node then discards the last sample.
  EXPECT_TRUE(control->wait_for("operator/input: the writer of the last sample is not alive",
                                std::chrono::seconds(3)));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  for (const auto& c : bus.commands_since(e.first_zero_s)) ASSERT_TRUE(is_zero(c.msg));
  EXPECT_EQ(control->stop(), 0);
}
