// The onboard failsafe over real DDS (DESIGN.md section 4): a command writer killed with
// SIGKILL brings the vehicle to rest within the command timeout plus one cycle, the
// reason turns from timeout to writer lost once the lease expires, fresh commands from a
// new writer resume it ramped; a writer that is alive but silent keeps the reason timeout.
#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>

#include "tests/integration/vehicle_io/vio_test_util.hpp"

using namespace cohelm;
using namespace cohelm::vio_test;
using cohelm::testing::bin;
using cohelm::testing::Process;

namespace {

// The failsafe with a measured velocity (zero setpoints: the onboard controller brakes to
// rest and holds it), here the true velocity; with the default `none` sensor the failsafe
// cuts the thrust instead (the last test).
const std::vector<std::string> kIdealSensor{"--set", "sim.velocity_sensor.kind=ideal"};
constexpr double kTimeoutS = 0.25;     // command.timeout_s default
constexpr double kRampS = 1.0;         // command.ramp_time_s default
constexpr double kStateCycleS = 0.02;  // rates.state_hz default 50
// Scheduling slack for a loaded 2-core machine: the DDS hop and a late wake-up.
constexpr double kSlackS = 0.015;
// The `none` failsafe case: the hull coasts on its damping for kCoastS, then moves less
// than kCreepBoundM in the kCreepWindowS after that (measured: see the test's output and
// services/vehicle_io/README.md).
constexpr double kCoastS = 12.0;
constexpr double kCreepWindowS = 3.0;
constexpr double kCreepBoundM = 0.03;

std::unique_ptr<Process> command_pub(const std::string& label, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> argv{bin("cohelm-topic"),
                                "pub",
                                "control/command",
                                "--json",
                                R"({"v_xi_m_s": 0.2, "depth_m": -1})",
                                "--rate",
                                "50",
                                "--wait-match",
                                "10"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return std::make_unique<Process>(label, argv);
}

double ns_to_s(int64_t ns) { return static_cast<double>(ns) * 1e-9; }

}  // namespace

TEST(VehicleIoFailsafe, SigkilledWriterStopsTheVehicleAndFreshCommandsResumeRamped) {
  dds::Participant pp(dds::resolve_domain(std::nullopt));
  Collector<Truth> truth(pp, dds::topics::kSimTruth);
  Collector<State> state(pp, dds::topics::kVehicleState);
  Collector<Command> seen(pp, dds::topics::kControlCommand);
  auto vio = start_vehicle_io(kIdealSensor);
  auto pub = command_pub("pub1");
  ASSERT_TRUE(state.wait_for([](const State& s) { return !s.failsafe; }, 15.0))
      << "commands never took effect";
  sleep_s(3.0);
  Truth cruising{};
  ASSERT_TRUE(truth.latest(cruising));
  ASSERT_NEAR(cruising.u_m_s, 0.2, 0.005);

  const double t_kill = mono_now();
  pub->signal(SIGKILL);
  Received<State> fs{};
  ASSERT_TRUE(state.wait_for([](const State& s) { return s.failsafe; }, 3.0, &fs, t_kill));
  sleep_s(0.05);  // any command still in flight has arrived by now
  const auto cmds = seen.all();
  ASSERT_FALSE(cmds.empty());
  int64_t last_cmd_ns = 0;
  for (const auto& c : cmds) last_cmd_ns = std::max(last_cmd_ns, c.v.stamp_ns);
  const double latency = ns_to_s(fs.v.stamp_ns - last_cmd_ns);
  std::printf("last command -> failsafe in vehicle/state: %.4f s (timeout %.3f s), reason %d\n", latency,
              kTimeoutS, static_cast<int>(fs.v.failsafe_reason));
  EXPECT_GE(latency, kTimeoutS);
  EXPECT_LE(latency, kTimeoutS + kStateCycleS + kSlackS);
  // The lease (0.5 s) is longer than the timeout, so the timeout fires first ...
  EXPECT_EQ(fs.v.failsafe_reason, cohelm_vehicle_FAILSAFE_COMMAND_TIMEOUT);
  // ... and the lost writer is reported once its lease expires.
  Received<State> lost{};
  ASSERT_TRUE(
      state.wait_for([](const State& s) { return s.failsafe_reason == cohelm_vehicle_FAILSAFE_WRITER_LOST; },
                     3.0, &lost, t_kill));
  std::printf("writer lost reported %.3f s after SIGKILL\n", lost.recv_s - t_kill);
  EXPECT_LE(lost.recv_s - t_kill, dds::QosConfig{}.command_lease_s + 0.3);

  // At rest within a few seconds; the thrusters wind down.
  Received<Truth> rest{};
  ASSERT_TRUE(
      truth.wait_for([](const Truth& t) { return std::abs(t.u_m_s) < 0.002; }, 5.0, &rest, fs.recv_s));
  std::printf("|u| < 2 mm/s %.2f s after the failsafe\n", rest.recv_s - fs.recv_s);
  sleep_s(0.5);
  for (const auto& r : state.since(fs.recv_s)) EXPECT_TRUE(r.v.failsafe);
  Truth still{};
  ASSERT_TRUE(truth.latest(still));
  EXPECT_LT(std::abs(still.u_m_s), 0.002);
  EXPECT_LT(std::abs(still.thrust_n_0) + std::abs(still.thrust_n_1) + std::abs(still.thrust_n_2) +
                std::abs(still.thrust_n_3),
            0.2);

  // A new writer: the failsafe clears and the speed follows the 1 s ramp, not a step.
  const double t_new = mono_now();
  auto pub2 = command_pub("pub2");
  Received<State> clear{};
  ASSERT_TRUE(state.wait_for([](const State& s) { return !s.failsafe; }, 15.0, &clear, t_new));
  EXPECT_EQ(clear.v.failsafe_reason, cohelm_vehicle_FAILSAFE_NONE);
  sleep_s(3.0);
  const double t_clear = ns_to_s(clear.v.stamp_ns);
  double u_half = -1.0;
  double worst_excess = -1.0;
  for (const auto& r : truth.since(clear.recv_s - 0.1)) {
    const double t = ns_to_s(r.v.stamp_ns) - t_clear;
    if (t < 0.0) continue;
    // The ramped setpoint bounds the speed: the controller's reference only lags behind it.
    worst_excess = std::max(worst_excess, r.v.u_m_s - 0.2 * std::min(1.0, t / kRampS));
    if (u_half < 0.0 && t >= 0.5 * kRampS) u_half = r.v.u_m_s;
  }
  Truth resumed{};
  ASSERT_TRUE(truth.latest(resumed));
  std::printf(
      "resume: u %.4f m/s half-way through the ramp, largest excess over the ramp %.5f m/s, u %.4f after 3 "
      "s\n",
      u_half, worst_excess, resumed.u_m_s);
  EXPECT_LT(worst_excess, 0.002);
  EXPECT_GT(u_half, 0.05);
  EXPECT_LT(u_half, 0.1) << "a step would be at ~0.19 m/s after 0.5 s (rise time 0.3 s)";
  EXPECT_NEAR(resumed.u_m_s, 0.2, 0.005);
}

TEST(VehicleIoFailsafe, SilentButAliveWriterTimesOutWithoutBeingLost) {
  dds::Participant pp(dds::resolve_domain(std::nullopt));
  Collector<State> state(pp, dds::topics::kVehicleState);
  auto vio = start_vehicle_io(kIdealSensor);
  // 100 samples (2 s), then the writer stays alive for 20 s without writing.
  auto pub = command_pub("pub", {"--count", "100", "--linger", "20"});
  Received<State> on{};
  ASSERT_TRUE(state.wait_for([](const State& s) { return !s.failsafe; }, 15.0, &on));
  Received<State> fs{};
  ASSERT_TRUE(state.wait_for([](const State& s) { return s.failsafe; }, 5.0, &fs, on.recv_s));
  EXPECT_EQ(fs.v.failsafe_reason, cohelm_vehicle_FAILSAFE_COMMAND_TIMEOUT);
  sleep_s(1.5);  // three leases: liveliness is asserted automatically, so the writer stays alive
  const auto after = state.since(fs.recv_s);
  ASSERT_GE(after.size(), 60u);
  for (const auto& r : after) {
    EXPECT_TRUE(r.v.failsafe);
    EXPECT_EQ(r.v.failsafe_reason, cohelm_vehicle_FAILSAFE_COMMAND_TIMEOUT);
  }
  EXPECT_GE(after.back().v.commands_applied, 95u);
}

// Issue 15's failsafe creep: with the default velocity sensor `none` the vehicle cannot
// brake on a velocity it does not measure (its estimate's accelerometer bias held ~0.2 N
// and ~1 cm/s in failsafe before), so the failsafe cuts the thrust while the vehicle stays
// armed: the thrusters spin down, the hull coasts to rest on its own damping and stays.
TEST(VehicleIoFailsafe, WithoutVelocitySensorTheFailsafeCutsTheThrustAndTheVehicleCoastsToRest) {
  dds::Participant pp(dds::resolve_domain(std::nullopt));
  Collector<Truth> truth(pp, dds::topics::kSimTruth);
  Collector<State> state(pp, dds::topics::kVehicleState);
  auto vio = start_vehicle_io();  // the default sensor: none
  auto pub = command_pub("pub");
  ASSERT_TRUE(state.wait_for([](const State& s) { return !s.failsafe; }, 15.0))
      << "commands never took effect";
  sleep_s(3.0);
  Truth cruising{};
  ASSERT_TRUE(truth.latest(cruising));
  EXPECT_GT(cruising.u_m_s, 0.15) << "the feed-forward alone drives it near the commanded 0.2 m/s";

  const double t_kill = mono_now();
  pub->signal(SIGKILL);
  Received<State> fs{};
  ASSERT_TRUE(state.wait_for([](const State& s) { return s.failsafe; }, 3.0, &fs, t_kill));
  sleep_s(kCoastS + kCreepWindowS + 0.2);
  for (const auto& r : state.since(fs.recv_s)) {
    EXPECT_TRUE(r.v.failsafe);
    EXPECT_TRUE(r.v.armed) << "the failsafe never disarms";
  }
  const auto after = truth.since(fs.recv_s);
  ASSERT_GT(after.size(), 500u);
  double max_thrust = 0.0, rise = 0.0, last_speed = 1e9;
  double t_creep0 = -1.0, x0 = 0.0, y0 = 0.0, creep = 0.0, speed_end = 0.0;
  for (const auto& r : after) {
    const double t = r.recv_s - fs.recv_s;
    const double speed = std::hypot(r.v.u_m_s, r.v.v_m_s);
    if (t > 1.0) {  // the thrusters' 0.08 s lag has spun them down by 1e-5 of their force
      for (double f : {r.v.thrust_n_0, r.v.thrust_n_1, r.v.thrust_n_2, r.v.thrust_n_3})
        max_thrust = std::max(max_thrust, std::abs(f));
    }
    if (t > 0.5) {
      rise = std::max(rise, speed - last_speed);
      last_speed = speed;
    }
    if (t >= kCoastS && t_creep0 < 0.0) {
      t_creep0 = t;
      x0 = r.v.x_m;
      y0 = r.v.y_m;
    }
    if (t_creep0 >= 0.0 && t <= t_creep0 + kCreepWindowS) {
      creep = std::hypot(r.v.x_m - x0, r.v.y_m - y0);
      speed_end = speed;
    }
  }
  std::printf(
      "none: largest thruster force from 1 s after the failsafe %.2e N, largest speed rise %.2e m/s, "
      "travelled "
      "%.4f m from %.1f to %.1f s after it (speed then %.4f m/s)\n",
      max_thrust, rise, creep, kCoastS, kCoastS + kCreepWindowS, speed_end);
  EXPECT_LT(max_thrust, 1e-3) << "zero thrust commands: the thrusters have spun down";
  EXPECT_LE(rise, 1e-6) << "a passive hull in still water only slows down";
  EXPECT_LT(creep, kCreepBoundM);
}
