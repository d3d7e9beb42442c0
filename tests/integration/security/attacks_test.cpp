// DDS Security against the attacks of issue 14, with real processes over real DDS on
// loopback: vehicle_io runs secured; a participant without security, one whose identity
// comes from a rogue CA with the same subject names, and one with an expired certificate
// never see the vehicle and never move it (commands_applied stays 0, thrust zero); the
// real control identity does; and when the commanding peer is replaced by a rejected one
// the onboard failsafe takes over as for a lost link.
#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <ctime>

#include "tests/integration/security/sec_util.hpp"
#include "tests/integration/vehicle_io/vio_test_util.hpp"

using namespace cohelm;
using namespace cohelm::vio_test;
using namespace cohelm::sec_test;
using cohelm::testing::bin;
using cohelm::testing::Process;

namespace {

constexpr double kTimeoutS = 0.25;  // vehicle_io command.timeout_s default
constexpr double kStateCycleS = 0.02;
// A loaded 2-core machine: the DDS hop, a late wake-up, the secured write path.
constexpr double kSlackS = 0.03;

std::unique_ptr<Process> commander(const std::string& label, const std::vector<std::string>& env) {
  return std::make_unique<Process>(
      label,
      std::vector<std::string>{bin("cohelm-topic"), "pub", "control/command", "--json",
                               R"({"v_xi_m_s": 0.2, "depth_m": -1})", "--rate", "50", "--wait-match", "3"},
      env);
}

double thrust_abs(const Truth& t) {
  return std::abs(t.thrust_n_0) + std::abs(t.thrust_n_1) + std::abs(t.thrust_n_2) + std::abs(t.thrust_n_3);
}

}  // namespace

TEST(SecurityAttacks, OnlyTheControlIdentityMovesTheVehicle) {
  const Material& m = material();
  dds::Participant pp = observer();
  Collector<State> state(pp, dds::topics::kVehicleState);
  Collector<Truth> truth(pp, dds::topics::kSimTruth);
  auto vio = start_vehicle_io({"--security", m.good, "--set", "sim.velocity_sensor.kind=ideal"});
  ASSERT_TRUE(vio->wait_for("secured as vehicle_io", std::chrono::seconds(1)));
  ASSERT_TRUE(state.wait_for([](const State&) { return true; }, 15.0)) << "the secured observer sees nothing";

  // Three attackers at once for 5 s: no security, a rogue CA, an expired certificate.
  const double t_attack = mono_now();
  auto plain = commander("plain", {});
  auto rogue = commander("rogue", as_role(m.rogue, "control"));
  auto plain_echo = cohelm::testing::run(
      "plain-echo", {bin("cohelm-topic"), "echo", "vehicle/state", "--count", "1", "--timeout", "5"});
  auto rogue_echo = cohelm::testing::run(
      "rogue-echo", {bin("cohelm-topic"), "echo", "vehicle/state", "--count", "1", "--timeout", "5"},
      std::chrono::seconds(30), as_role(m.rogue, "recorder"));
  auto expired =
      cohelm::testing::run("expired", {bin("cohelm-topic"), "pub", "control/command", "--json", "{}"},
                           std::chrono::seconds(30), as_role(m.expired, "control"));
  // Neither eavesdropper received a state (echo exits 1 when fewer than --count arrived).
  EXPECT_EQ(plain_echo.first, 1) << plain_echo.second;
  EXPECT_EQ(plain_echo.second.find("stamp_ns"), std::string::npos) << plain_echo.second;
  EXPECT_EQ(rogue_echo.first, 1) << rogue_echo.second;
  EXPECT_EQ(rogue_echo.second.find("stamp_ns"), std::string::npos) << rogue_echo.second;
  // The expired identity is refused by its own security plugin: exit 2 naming the file.
  EXPECT_EQ(expired.first, 2) << expired.second;
  EXPECT_NE(expired.second.find(m.expired + "/control/cert.pem"), std::string::npos) << expired.second;
  EXPECT_TRUE(plain->running());
  EXPECT_TRUE(rogue->running());
  const auto attacked = state.since(t_attack);
  ASSERT_GE(attacked.size(), 150u) << "vehicle/state should arrive at 50 Hz";
  for (const auto& r : attacked) {
    ASSERT_TRUE(r.v.failsafe);
    ASSERT_EQ(r.v.commands_applied, 0u);
  }
  for (const auto& r : truth.since(t_attack)) ASSERT_LT(thrust_abs(r.v), 1e-6);
  std::printf("under attack for %.1f s: %zu states, all failsafe, commands_applied 0, thrust 0\n",
              mono_now() - t_attack, attacked.size());

  // The real control identity: commands are applied.
  auto good = commander("control", as_role(m.good, "control"));
  Received<State> on{};
  ASSERT_TRUE(state.wait_for([](const State& s) { return !s.failsafe && s.commands_applied > 0; }, 20.0, &on))
      << "the secured control identity did not move the vehicle";
  sleep_s(3.0);
  Truth cruising{};
  ASSERT_TRUE(truth.latest(cruising));
  EXPECT_NEAR(cruising.u_m_s, 0.2, 0.005);

  // The commanding peer is replaced by a rejected one (rogue identity under the same name):
  // nothing it sends is accepted, so the failsafe fires within the command timeout.
  const double t_swap = mono_now();
  good->signal(SIGKILL);
  auto rogue2 = commander("rogue2", as_role(m.rogue, "control"));
  Received<State> fs{};
  ASSERT_TRUE(state.wait_for([](const State& s) { return s.failsafe; }, 3.0, &fs, t_swap));
  const double latency = fs.recv_s - t_swap;
  std::printf("control replaced by a rejected identity: failsafe %.3f s later (timeout %.2f s)\n", latency,
              kTimeoutS);
  EXPECT_LE(latency, kTimeoutS + kStateCycleS + kSlackS + 0.05);
  sleep_s(3.0);
  const auto after = state.since(fs.recv_s);
  ASSERT_GE(after.size(), 100u);
  for (const auto& r : after) {
    EXPECT_TRUE(r.v.failsafe);
    EXPECT_EQ(r.v.commands_applied, fs.v.commands_applied) << "a command was applied after the swap";
  }
  Truth still{};
  ASSERT_TRUE(truth.latest(still));
  EXPECT_LT(std::abs(still.u_m_s), 0.01);
  EXPECT_TRUE(rogue2->running());
  EXPECT_EQ(vio->stop(), 0);
}

// A peer that loses its identity while commanding: control's certificate ends during the
// run; Cyclone drops the participant at that moment, the command writer is lost to
// vehicle_io, and the failsafe takes over and stays.
TEST(SecurityAttacks, CommanderWhoseCertificateExpiresHandsOverToTheFailsafe) {
  const Material& m = material();
  constexpr int kValidForS = 20;  // long enough to start both processes on a loaded machine
  const std::time_t end = std::time(nullptr) + kValidForS;
  std::tm tm{};
  gmtime_r(&end, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d%H%M%SZ", &tm);
  const std::string dir = m.root + "/expiring";
  const auto issued = security_sh({"issue", m.good, "control", "--out", dir, "--end", stamp});
  ASSERT_EQ(issued.first, 0) << issued.second;

  dds::Participant pp = observer();
  Collector<State> state(pp, dds::topics::kVehicleState);
  Collector<Truth> truth(pp, dds::topics::kSimTruth);
  auto vio = start_vehicle_io({"--security", m.good, "--set", "sim.velocity_sensor.kind=ideal"});
  auto cmd = commander("expiring", as_role(dir, "control"));
  Received<State> on{};
  ASSERT_TRUE(state.wait_for([](const State& s) { return !s.failsafe && s.commands_applied > 0; },
                             kValidForS - 5.0, &on))
      << "commands were not applied before the certificate ended";
  // The failsafe that the end of the certificate causes is the one that lasts: the last
  // change into failsafe. One before it that cleared again is a command gap on a loaded
  // machine (the timeout doing its job while the certificate was still valid), counted and
  // shown; the lasting one must begin at the certificate's end, not before.
  auto stamp_s = [](const State& s) { return static_cast<double>(s.stamp_ns) * 1e-9; };
  Received<State> first{};
  ASSERT_TRUE(state.wait_for(
      [&](const State& s) { return s.failsafe && stamp_s(s) >= static_cast<double>(end) - 0.05; },
      kValidForS + 10.0, &first, on.recv_s))
      << "no failsafe after the certificate ended";
  EXPECT_TRUE(cmd->running()) << "the commander itself keeps trying; nothing it sends arrives";
  sleep_s(4.0);
  const auto after = state.since(on.recv_s);
  ASSERT_FALSE(after.empty());
  std::size_t last_change = after.size();
  int transient = 0;
  for (std::size_t i = 0; i < after.size(); ++i) {
    const bool was = i > 0 && after[i - 1].v.failsafe;
    if (after[i].v.failsafe && !was) {
      if (last_change != after.size()) ++transient;
      last_change = i;
    }
  }
  ASSERT_LT(last_change, after.size());
  const Received<State>& fs = after[last_change];
  const double after_end_s = stamp_s(fs.v) - static_cast<double>(end);
  std::printf("certificate ended; failsafe (reason %d) %.3f s after its notAfter (%d transient before)\n",
              static_cast<int>(fs.v.failsafe_reason), after_end_s, transient);
  // notAfter has whole seconds; the expiry timer and the command timeout follow it.
  EXPECT_GT(after_end_s, -0.05) << "the lasting failsafe began before the certificate ended";
  EXPECT_LT(after_end_s, 3.0);
  for (std::size_t i = last_change; i < after.size(); ++i) {
    EXPECT_TRUE(after[i].v.failsafe);
    EXPECT_EQ(after[i].v.commands_applied, fs.v.commands_applied);
  }
  Truth still{};
  ASSERT_TRUE(truth.latest(still));
  EXPECT_LT(std::abs(still.u_m_s), 0.01);
  EXPECT_EQ(vio->stop(), 0);
}
