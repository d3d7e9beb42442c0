// vehicle_io over real DDS: commands move the simulated vehicle as asked, bad commands
// never reach it, the simulation can run faster than real time, and TRIAL_START puts the
// vehicle back at the scenario's start, at rest until fresh commands come.
#include <gtest/gtest.h>

#include <cmath>

#include "common/dds/json.hpp"
#include "common/geometry/se2.hpp"
#include "tests/integration/vehicle_io/vio_test_util.hpp"

using namespace cohelm;
using namespace cohelm::vio_test;

namespace {

// u_path's start pose (deploy/scenarios/u_path.yaml): heading -x along the first straight.
constexpr double kStartX = 4.9;
constexpr double kStartY = 0.55;
constexpr double kStartTheta = geometry::kPi;

std::size_t count_lines(cohelm::testing::Process& p, const std::string& needle) {
  std::size_t n = 0;
  for (const std::string& l : p.lines()) n += l.find(needle) != std::string::npos ? 1u : 0u;
  return n;
}

// vehicle_io started, with this process collecting truth and state and commanding 0.2 m/s
// forward at 50 Hz.
struct Cruising {
  dds::Participant pp{dds::resolve_domain(std::nullopt)};
  Collector<Truth> truth{pp, dds::topics::kSimTruth};
  Collector<State> state{pp, dds::topics::kVehicleState};
  // The ideal velocity sensor: these tests measure the simulator's velocity tracking, not
  // the sensing of a stock BlueROV2 (issue 15's default none drifts by ~0.01 m/s).
  std::unique_ptr<cohelm::testing::Process> vio{
      start_vehicle_io({"--set", "sim.velocity_sensor.kind=ideal"})};
  CommandStream cmd{pp};
};

}  // namespace

TEST(VehicleIoMotion, ForwardCommandMovesTruthAtThatSpeed) {
  Cruising rig;
  auto& [pp, truth, state, vio, cmd] = rig;
  ASSERT_TRUE(cmd.wait_matched(10.0));
  cmd.set(0.2);
  cmd.start();
  // Ramp-in after the start-up failsafe (1 s) plus the controller's rise (~0.3 s) and margin.
  sleep_s(3.0);
  const double t0 = mono_now();
  sleep_s(3.0);
  const auto w = truth.since(t0);
  ASSERT_GE(w.size(), 250u) << "sim/truth should arrive at 100 Hz";

  const double mean_u = mean_of(w, [](const Truth& t) { return t.u_m_s; });
  double max_dev = 0.0;
  for (const auto& r : w) max_dev = std::max(max_dev, std::abs(r.v.u_m_s - 0.2));
  const Truth& a = w.front().v;
  const Truth& b = w.back().v;
  const double dt_sim = b.sim_time_s - a.sim_time_s;
  const double dx = b.x_m - a.x_m;
  const double dy = b.y_m - a.y_m;
  const double dt_wall = static_cast<double>(b.stamp_ns - a.stamp_ns) * 1e-9;
  std::printf(
      "mean u %.5f m/s, max |u - 0.2| %.5f, displacement %.4f m over %.3f s sim = %.5f m/s, sim/wall %.4f\n",
      mean_u, max_dev, std::hypot(dx, dy), dt_sim, std::hypot(dx, dy) / dt_sim, dt_sim / dt_wall);
  EXPECT_NEAR(mean_u, 0.2, 0.002);
  EXPECT_LT(max_dev, 0.005);
  // Forward is -x at the start heading; nothing sideways.
  EXPECT_NEAR(dx / dt_sim, -0.2, 0.003);
  EXPECT_NEAR(dy, 0.0, 1e-3);
  EXPECT_NEAR(geometry::wrap_pi(b.theta_rad - kStartTheta), 0.0, 1e-3);
  EXPECT_NEAR(dt_sim / dt_wall, 1.0, 0.03) << "real-time pacing";
  // The truth's path terms: on the first straight, on the path, s grows with the travel.
  EXPECT_NEAR(b.s_m - a.s_m, -dx, 2e-3);
  EXPECT_NEAR(b.e2_m, 0.0, 1e-3);
  EXPECT_NEAR(b.rho_1_m, 0.0, 1e-9);

  State s{};
  ASSERT_TRUE(state.latest(s));
  EXPECT_FALSE(s.failsafe);
  EXPECT_EQ(s.failsafe_reason, cohelm_vehicle_FAILSAFE_NONE);
  EXPECT_NEAR(s.v_xi_m_s, 0.2, 0.005);
  EXPECT_NEAR(s.camera_distance_m, 0.7, 1e-9) << "default depth 0.8 m, camera 0.1 m above the origin";
  EXPECT_GT(s.commands_applied, 200u);
  EXPECT_EQ(s.commands_dropped, 0u);
}

TEST(VehicleIoMotion, RateFactorRunsTheSimulationFaster) {
  dds::Participant pp(dds::resolve_domain(std::nullopt));
  Collector<Truth> truth(pp, dds::topics::kSimTruth);
  auto vio = start_vehicle_io({"--rate-factor", "4", "--set", "sim.velocity_sensor.kind=ideal"});
  CommandStream cmd(pp);
  ASSERT_TRUE(cmd.wait_matched(10.0));
  cmd.set(0.2);
  cmd.start();
  sleep_s(2.0);
  const double t0 = mono_now();
  sleep_s(2.0);
  const auto w = truth.since(t0);
  ASSERT_GE(w.size(), 150u);
  const Truth& a = w.front().v;
  const Truth& b = w.back().v;
  const double dt_sim = b.sim_time_s - a.sim_time_s;
  const double ratio = dt_sim / (static_cast<double>(b.stamp_ns - a.stamp_ns) * 1e-9);
  const double speed = std::hypot(b.x_m - a.x_m, b.y_m - a.y_m) / dt_sim;
  std::printf("rate factor 4: sim/wall %.4f, speed %.5f m/s per sim second, %zu truth samples in 2 s\n",
              ratio, speed, w.size());
  EXPECT_NEAR(ratio, 4.0, 0.12);
  EXPECT_NEAR(speed, 0.2, 0.003) << "the dynamics are the same in sim time";
  EXPECT_GE(static_cast<double>(w.size()) / 2.0, 90.0) << "publication rates stay wall-clock";
}

TEST(VehicleIoMotion, NonFiniteAndHugeCommandsAreDroppedAndMotionIsUnaffected) {
  Cruising rig;
  auto& [pp, truth, state, vio, cmd] = rig;
  ASSERT_TRUE(cmd.wait_matched(10.0));
  cmd.set(0.2);
  cmd.start();
  sleep_s(3.0);
  State s0{};
  ASSERT_TRUE(state.latest(s0));
  ASSERT_FALSE(s0.failsafe);
  const double t0 = mono_now();

  const double nan = std::nan("");
  const double inf = HUGE_VAL;
  struct Bad {
    const char* why;
    double v_xi, v_eta, omega, depth;
  };
  const std::vector<Bad> kinds{
      {"non-finite velocity", nan, 0.0, 0.0, -1.0},   {"non-finite velocity", 0.2, 0.0, inf, -1.0},
      {"velocity out of range", 0.2, 0.0, 1e9, -1.0}, {"velocity out of range", 0.2, 5.0, 0.0, -1.0},
      {"non-finite depth", 0.2, 0.0, 0.0, nan},       {"depth out of range", 0.2, 0.0, 0.0, 100.0},
  };
  // Each burst: 4 bad samples 30 ms apart (one per vehicle_io step at least), i.e. no valid
  // command for ~0.14 s, well inside the 0.25 s timeout; then valid ones again.
  constexpr int kPerBurst = 4;
  uint32_t dropped_before = s0.commands_dropped;
  for (const Bad& k : kinds) {
    SCOPED_TRACE(k.why);
    cmd.stop();
    cmd.set(k.v_xi, k.v_eta, k.omega, k.depth);
    for (int i = 0; i < kPerBurst; ++i) {
      cmd.write_one();
      sleep_s(0.03);
    }
    cmd.set(0.2);
    cmd.start();
    sleep_s(0.4);
    State s{};
    ASSERT_TRUE(state.latest(s));
    const uint32_t rise = s.commands_dropped - dropped_before;
    // Keep-last-1 may merge two samples if vehicle_io is descheduled for 30 ms; never more.
    EXPECT_GE(rise, 2u);
    EXPECT_LE(rise, static_cast<uint32_t>(kPerBurst));
    dropped_before = s.commands_dropped;
  }
  sleep_s(0.5);
  const auto w = truth.since(t0);
  ASSERT_GE(w.size(), 300u);
  double max_du = 0.0, max_v = 0.0, max_r = 0.0;
  bool finite = true;
  for (const auto& r : w) {
    max_du = std::max(max_du, std::abs(r.v.u_m_s - 0.2));
    max_v = std::max(max_v, std::abs(r.v.v_m_s));
    max_r = std::max(max_r, std::abs(r.v.r_rad_s));
    finite = finite && dds::all_finite(r.v);
  }
  std::printf(
      "during %zu bad commands: max |u - 0.2| %.5f m/s, max |v| %.5f m/s, max |r| %.5f rad/s, dropped %u\n",
      kinds.size() * kPerBurst, max_du, max_v, max_r, dropped_before - s0.commands_dropped);
  EXPECT_TRUE(finite);
  EXPECT_LT(max_du, 0.005);
  EXPECT_LT(max_v, 0.002);
  EXPECT_LT(max_r, 0.002);
  for (const auto& r : state.since(t0)) EXPECT_FALSE(r.v.failsafe) << "a bad command is not a timeout";
  // One log line per burst, and one when valid commands return.
  EXPECT_EQ(count_lines(*vio, "control/command dropped ("), kinds.size());
  EXPECT_EQ(count_lines(*vio, "control/command valid again after"), kinds.size());
  for (const Bad& k : kinds)
    EXPECT_GE(count_lines(*vio, std::string("dropped (") + k.why + ")"), 1u) << k.why;
}

TEST(VehicleIoMotion, TrialStartResetsThePoseAndWaitsForFreshCommands) {
  dds::Participant pp(dds::resolve_domain(std::nullopt));
  Collector<Truth> truth(pp, dds::topics::kSimTruth);
  Collector<State> state(pp, dds::topics::kVehicleState);
  dds::Writer<cohelm_mission_TrialEvent> events(pp, std::string(dds::topics::kTrialEvent),
                                                dds::Profile::Latched, {});
  // Ideal velocity sensor: at rest after the reset means exactly at rest (issue 15's none drifts).
  auto vio = start_vehicle_io({"--set", "sim.velocity_sensor.kind=ideal"});
  CommandStream cmd(pp);
  ASSERT_TRUE(cmd.wait_matched(10.0));
  auto at_start = [](const Truth& t) {
    return std::abs(t.x_m - kStartX) < 1e-9 && std::abs(t.y_m - kStartY) < 1e-9 &&
           std::abs(geometry::wrap_pi(t.theta_rad - kStartTheta)) < 1e-9;
  };
  auto trial_start = [&](uint32_t index) {
    cohelm_mission_TrialEvent e{};
    e.stamp_ns = dds::now_ns();
    e.kind = cohelm_mission_EVENT_TRIAL_START;
    e.trial_index = index;
    e.participant = -1;
    ASSERT_TRUE(events.write(e));
  };

  // Drive a curve, then let the commands stop.
  cmd.set(0.2, 0.0, 0.3);
  cmd.start();
  sleep_s(3.5);
  cmd.stop();
  ASSERT_TRUE(state.wait_for([](const State& s) { return s.failsafe; }, 2.0));
  Truth moved{};
  ASSERT_TRUE(truth.latest(moved));
  ASSERT_GT(std::hypot(moved.x_m - kStartX, moved.y_m - kStartY), 0.2);
  ASSERT_GT(std::abs(geometry::wrap_pi(moved.theta_rad - kStartTheta)), 0.3);

  // Trial 1 starts: back at the start pose, at rest, and it stays there without commands.
  double t_event = mono_now();
  trial_start(1);
  Received<Truth> first{};
  ASSERT_TRUE(truth.wait_for(at_start, 3.0, &first, t_event));
  std::printf("reset seen %.3f s after TRIAL_START\n", first.recv_s - t_event);
  EXPECT_LT(first.recv_s - t_event, 0.5);
  EXPECT_GT(first.v.sim_time_s, moved.sim_time_s) << "sim time runs on across trials";
  sleep_s(1.0);
  const auto rest = truth.since(first.recv_s);
  ASSERT_GE(rest.size(), 80u);
  for (const auto& r : rest) {
    EXPECT_TRUE(at_start(r.v));
    EXPECT_EQ(r.v.u_m_s, 0.0);
    EXPECT_EQ(r.v.r_rad_s, 0.0);
    EXPECT_NEAR(r.v.s_m, 0.0, 1e-9);
    EXPECT_FALSE(r.v.goal_reached);
  }
  State s{};
  ASSERT_TRUE(state.latest(s));
  EXPECT_TRUE(s.failsafe);
  EXPECT_EQ(s.failsafe_reason, cohelm_vehicle_FAILSAFE_NO_COMMAND) << "the gate forgot the last command";

  // Fresh commands move it again; a second trial start resets it again while commands flow.
  cmd.set(0.2);
  cmd.start();
  ASSERT_TRUE(state.wait_for([](const State& x) { return !x.failsafe; }, 2.0, nullptr, mono_now()));
  sleep_s(2.5);
  ASSERT_TRUE(truth.latest(moved));
  EXPECT_LT(moved.x_m, kStartX - 0.2);
  t_event = mono_now();
  trial_start(2);
  ASSERT_TRUE(truth.wait_for(at_start, 3.0, &first, t_event));
  EXPECT_EQ(first.v.u_m_s, 0.0);
  sleep_s(0.3);
  Truth after{};
  ASSERT_TRUE(truth.latest(after));
  // Commands resume at once but ramped: 0.3 s into a 1 s ramp the vehicle is far below 0.2 m/s.
  EXPECT_GT(after.u_m_s, 0.0);
  EXPECT_LT(after.u_m_s, 0.08);
  EXPECT_EQ(count_lines(*vio, "start: vehicle reset to"), 2u);
}
