// The pilot's arm / disarm over real DDS, end to end: the real haptic_console (sim device,
// no hand, its buttons scripted through the same ButtonLogic and PilotArm as a gamepad's)
// asks, the real vehicle_io (sim backend) acts while a command stream keeps asking for
// 0.2 m/s: the disarm button -> zero thrust on sim/truth and armed false, failsafe DISARMED
// on vehicle/state; then the arm chord (start + back held) -> armed, thrust and speed back.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tests/integration/vehicle_io/vio_test_util.hpp"

using namespace cohelm;
using namespace cohelm::vio_test;
using cohelm::testing::bin;
using cohelm::testing::Process;
using Input = cohelm_input_OperatorInput;

namespace {

double thrust_abs_max(const Truth& t) {
  return std::max(
      {std::abs(t.thrust_n_0), std::abs(t.thrust_n_1), std::abs(t.thrust_n_2), std::abs(t.thrust_n_3)});
}

}  // namespace

TEST(VehicleIoArming, ThePilotsDisarmStopsTheThrustersAndTheChordArmsAgain) {
  dds::Participant pp(dds::resolve_domain(std::nullopt));
  Collector<Truth> truth(pp, dds::topics::kSimTruth);
  Collector<State> state(pp, dds::topics::kVehicleState);
  Collector<Input> input(pp, dds::topics::kOperatorInput);
  auto vio = start_vehicle_io({"--set", "sim.velocity_sensor.kind=ideal"});
  Process cmd("command", {bin("cohelm-topic"), "pub", "control/command", "--json",
                          R"({"v_xi_m_s": 0.2, "depth_m": -1})", "--rate", "50", "--wait-match", "10"});
  ASSERT_TRUE(state.wait_for([](const State& s) { return s.armed && !s.failsafe; }, 15.0))
      << "commands never took effect";

  // Times from the console's first loop cycle: disarm at 4 s, the chord at 8 s (0.8 s held).
  Process console("console",
                  {bin("haptic_console"), "--device", "sim", "--hand", "none", "--set",
                   "sim.button_script=4 b 0.1; 8 start+back 0.8", "--set", "console.stats_period_s=0"});
  ASSERT_TRUE(console.wait_ready(std::chrono::seconds(20)));
  const double t_start = mono_now();
  sleep_s(3.0);
  Truth cruising{};
  ASSERT_TRUE(truth.latest(cruising));
  EXPECT_NEAR(cruising.u_m_s, 0.2, 0.01) << "cruising before the disarm";
  EXPECT_GT(thrust_abs_max(cruising), 0.1);

  // The disarm button.
  Received<Input> disarm{};
  ASSERT_TRUE(input.wait_for([](const Input& m) { return m.arm_request_count == 1; }, 10.0, &disarm));
  EXPECT_EQ(disarm.v.arm_request, cohelm_input_ARM_REQUEST_DISARM);
  Received<State> off{};
  ASSERT_TRUE(state.wait_for([](const State& s) { return !s.armed; }, 3.0, &off, disarm.recv_s - 0.5));
  std::printf("disarm request (operator/input stamp) -> vehicle/state armed false: %.1f ms\n",
              1e-6 * static_cast<double>(off.v.stamp_ns - disarm.v.stamp_ns));
  EXPECT_TRUE(off.v.failsafe);
  EXPECT_EQ(off.v.failsafe_reason, cohelm_vehicle_FAILSAFE_DISARMED);
  EXPECT_LT(off.v.stamp_ns - disarm.v.stamp_ns, 500'000'000) << "within 0.5 s";
  sleep_s(1.2);  // commands still arrive at 0.2 m/s: the thrusters are commanded zero
  // The thrusters spin down with their first-order lag (sim.thrusters.time_constant_s, 0.08 s):
  // after 0.6 s (7.5 time constants) a few N have fallen below 0.02 N, and they never rise.
  double prev = 1e9;
  for (const auto& t : truth.since(off.recv_s)) {
    ASSERT_LE(thrust_abs_max(t.v), prev + 1e-9) << "thrust rising while disarmed";
    prev = thrust_abs_max(t.v);
    if (t.recv_s > off.recv_s + 0.6) {
      ASSERT_LT(thrust_abs_max(t.v), 0.02) << "thrust while disarmed";
    }
  }
  std::printf("thrust 1.2 s after the disarm: %.2e N (cruising: %.2f N)\n", prev, thrust_abs_max(cruising));
  for (const auto& s : state.since(off.recv_s + 0.1)) ASSERT_FALSE(s.v.armed);
  EXPECT_TRUE(console.wait_for(R"(pilot asks to disarm the vehicle \(request 1\))", std::chrono::seconds(1)));
  EXPECT_TRUE(vio->wait_for(R"(the pilot asks to DISARM \(request 1\))", std::chrono::seconds(1)));

  // The chord on a disarmed vehicle: ARM.
  Received<Input> arm{};
  ASSERT_TRUE(input.wait_for([](const Input& m) { return m.arm_request_count == 2; }, 10.0, &arm));
  EXPECT_EQ(arm.v.arm_request, cohelm_input_ARM_REQUEST_ARM);
  EXPECT_GT(arm.recv_s - t_start, 8.0) << "the chord acts once held 0.5 s, not before";
  Received<State> on{};
  ASSERT_TRUE(
      state.wait_for([](const State& s) { return s.armed && !s.failsafe; }, 5.0, &on, arm.recv_s - 0.5));
  std::printf("arm request -> vehicle/state armed and out of failsafe: %.1f ms\n",
              1e-6 * static_cast<double>(on.v.stamp_ns - arm.v.stamp_ns));
  sleep_s(2.5);  // ramped back in over command.ramp_time_s (1 s)
  Truth again{};
  ASSERT_TRUE(truth.latest(again));
  EXPECT_NEAR(again.u_m_s, 0.2, 0.01) << "cruising again";
  EXPECT_GT(thrust_abs_max(again), 0.1);
  // Every operator/input sample carries the new fields; the gain stayed at full.
  for (const auto& m : input.all()) ASSERT_EQ(m.v.speed_gain, 1.0);
  EXPECT_EQ(console.stop(), 0);
  EXPECT_EQ(vio->stop(), 0);
}
