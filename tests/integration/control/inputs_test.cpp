// Rejected inputs of the real control process: non-finite and out-of-range samples are
// dropped and counted in control/status, logged once per burst of each fault kind, and
// change nothing in what the node commands. And a configuration that only the core's
// cross-field checks reject exits with status 2 naming the key.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "common/dds/topics.hpp"
#include "tests/integration/control/control_bus.hpp"

using namespace cohelm::testing;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
// A bad sample must sit in the node's keep-last-1 reader for longer than one 20 ms
// cycle before a good one replaces it, or the node never sees it.
constexpr auto kHold = std::chrono::milliseconds(45);

bool same_command(const CommandMsg& a, const CommandMsg& b) {
  return a.v_xi_m_s == b.v_xi_m_s && a.v_eta_m_s == b.v_eta_m_s && a.omega_rad_s == b.omega_rad_s &&
         a.depth_m == b.depth_m && a.mode == b.mode;
}

uint32_t dropped_now(ControlBus& bus) {
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const auto s = bus.last_status();
  return s ? s->msg.inputs_dropped : 0u;
}

}  // namespace

TEST(ControlInputs, BadOperatorSamplesAreDroppedCountedLoggedOncePerBurstAndChangeNothing) {
  auto control = start_control({"control.depth_setpoint_m=1.5"});
  ControlBus bus;
  const OperatorMsg good = operator_input(0.2, 0.12);
  bus.feed_operator(good);
  ASSERT_TRUE(bus.wait_until(
      [](const CommandMsg& c, const StatusMsg&, const GuidanceMsg&) { return c.v_xi_m_s == 0.2; }, 10.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const CommandMsg baseline = bus.last_command()->msg;
  EXPECT_EQ(baseline.depth_m, 1.5) << "control.depth_setpoint_m reaches every command";
  EXPECT_GT(baseline.omega_rad_s, 0.0);
  bus.feed_operator(std::nullopt);
  std::this_thread::sleep_for(std::chrono::milliseconds(15));

  // One burst: each bad sample followed by a good one, 90 ms apart (well inside the 0.2 s
  // timeout), four fault kinds.
  auto nan_phi = good;
  nan_phi.phi_y_rad = kNaN;
  auto big_stick = good;
  big_stick.stick_x = 1.5;
  auto inf_force = good;
  inf_force.hand_force_n = kInf;  // not used by the law, still checked
  auto fast = good;
  fast.speed_m_s = -3.0;  // beyond inputs.speed_input_max_m_s = 1
  const std::vector<OperatorMsg> burst{nan_phi, nan_phi,   big_stick, nan_phi, inf_force, nan_phi, fast,
                                       nan_phi, big_stick, nan_phi,   nan_phi, inf_force, nan_phi, nan_phi};
  const double t0 = now_s();
  for (const OperatorMsg& bad : burst) {
    ASSERT_TRUE(bus.write_operator(bad));
    std::this_thread::sleep_for(kHold);
    ASSERT_TRUE(bus.write_operator(good));
    std::this_thread::sleep_for(kHold);
  }
  EXPECT_EQ(dropped_now(bus), burst.size()) << "every bad sample dropped and counted";
  const auto during = bus.commands_since(t0);
  ASSERT_GT(during.size(), 40u);
  for (const auto& c : during)
    ASSERT_TRUE(same_command(c.msg, baseline)) << "a dropped sample changed the command";
  for (const auto& s : bus.statuses_since(t0)) ASSERT_EQ(s.msg.reason, cohelm_control_ASSIST_MANUAL_MODE);
  EXPECT_EQ(control->count("operator/input: dropping samples with non-finite phi_y_rad"), 1);
  EXPECT_EQ(control->count("operator/input: dropping samples with out-of-range stick_x"), 1);
  EXPECT_EQ(control->count("operator/input: dropping samples with non-finite hand_force_n"), 1);
  EXPECT_EQ(control->count("operator/input: dropping samples with out-of-range speed_m_s"), 1);
  EXPECT_EQ(control->count("dropping samples"), 4) << "one line per fault kind in a burst";

  // After control.fault_log_quiet_s (1 s) without it, the same fault starts a new burst.
  bus.feed_operator(good);
  std::this_thread::sleep_for(std::chrono::milliseconds(1200));
  bus.feed_operator(std::nullopt);
  std::this_thread::sleep_for(std::chrono::milliseconds(15));
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(bus.write_operator(nan_phi));
    std::this_thread::sleep_for(kHold);
    ASSERT_TRUE(bus.write_operator(good));
    std::this_thread::sleep_for(kHold);
  }
  EXPECT_EQ(dropped_now(bus), burst.size() + 3);
  EXPECT_EQ(control->count("operator/input: dropping samples with non-finite phi_y_rad"), 2);
  for (const auto& c : bus.commands_since(t0)) ASSERT_TRUE(same_command(c.msg, baseline));

  // Only bad samples: the last good one ages out and the dead man fires. No bad sample
  // ever reaches the law as fresh.
  for (int i = 0; i < 30; ++i) {
    ASSERT_TRUE(bus.write_operator(nan_phi));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const auto s = bus.last_status();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->msg.reason, cohelm_control_ASSIST_DEADMAN);
  EXPECT_EQ(bus.last_command()->msg.v_xi_m_s, 0.0);
  EXPECT_EQ(control->stop(), 0);
}

TEST(ControlInputs, BadPathAndVehicleSamplesAreDroppedAndTheAssistanceCarriesOn) {
  auto control = start_control({"control.default_mode=cc", "blend.blend_time_s=0.2"});
  ControlBus bus;
  bus.feed_operator(operator_input(0.2, 0.0));
  const PathMsg good = path_observation(true, 0.2, 0.1, 0.0);
  const auto vehicle = ControlBus::vehicle_state();
  auto tick = [&](const PathMsg& p, const cohelm_vehicle_VehicleState& v) {
    EXPECT_TRUE(bus.write_path(p));
    EXPECT_TRUE(bus.write_vehicle(v));
    std::this_thread::sleep_for(kHold);
  };
  for (int i = 0; i < 20; ++i) tick(good, vehicle);
  ASSERT_TRUE(bus.wait_until(
      [](const CommandMsg&, const StatusMsg& s, const GuidanceMsg&) {
        return s.reason == cohelm_control_ASSIST_ACTIVE && s.blend == 1.0;
      },
      5.0));
  const StatusMsg before = bus.last_status()->msg;

  auto nan_e2 = good;
  nan_e2.e2_m = kNaN;
  auto far = good;
  far.e2_m = 2.5;  // beyond inputs.e2_input_max_m = 2
  auto invalid_nan = path_observation(false);
  invalid_nan.confidence = kNaN;  // ignored by the law, still checked
  auto nan_yaw = vehicle;
  nan_yaw.yaw_rad = kNaN;
  const double t0 = now_s();
  tick(nan_e2, vehicle);
  tick(good, nan_yaw);
  tick(far, vehicle);
  tick(good, vehicle);
  tick(invalid_nan, nan_yaw);
  tick(nan_e2, vehicle);
  tick(good, vehicle);
  EXPECT_EQ(dropped_now(bus), 6u);  // 4 observations, 2 vehicle states
  for (const auto& s : bus.statuses_since(t0)) {
    ASSERT_EQ(s.msg.reason, cohelm_control_ASSIST_ACTIVE) << "dropped samples neither invalidate nor refresh";
    ASSERT_EQ(s.msg.e2_m, before.e2_m);
    ASSERT_EQ(s.msg.beta_rad, before.beta_rad);
  }
  EXPECT_EQ(control->count("vision/path: dropping samples with non-finite e2_m"), 1);
  EXPECT_EQ(control->count("vision/path: dropping samples with out-of-range e2_m"), 1);
  EXPECT_EQ(control->count("vision/path: dropping samples with non-finite confidence"), 1);
  EXPECT_EQ(control->count("vehicle/state: dropping samples with non-finite yaw_rad"), 1);
  EXPECT_EQ(control->stop(), 0);
}

// The core needs nothing from mission/path; the node checks the path's tightest arc
// against its limits, and drops a map with a non-finite number like any other input.
TEST(ControlInputs, MissionPathIsCheckedAgainstTheLimits) {
  cohelm::dds::Participant pp(cohelm::dds::resolve_domain(std::nullopt));
  cohelm::dds::Writer<cohelm_mission_PathMap> w(pp, std::string(cohelm::dds::topics::kMissionPath),
                                                cohelm::dds::Profile::Latched, cohelm::dds::QosConfig{});
  cohelm::dds::Owned<cohelm_mission_PathMap> map;
  std::snprintf(map->name, sizeof map->name, "%s", "two_arcs");
  auto& seg = map->segments;
  seg._buffer = static_cast<cohelm_mission_Segment*>(dds_alloc(3 * sizeof(cohelm_mission_Segment)));
  seg._length = seg._maximum = 3;
  seg._release = true;
  seg._buffer[0] = {1.0, 0.0};
  seg._buffer[1] = {0.5, -2.0};  // R 0.5 m to the right: 2 1/m x 0.35 m/s = 0.7 rad/s > 0.5
  seg._buffer[2] = {1.2, 0.8};
  map->stamp_ns = cohelm::dds::now_ns();
  ASSERT_TRUE(w.write(map.get()));  // before control starts: it joins late and still gets it

  auto control = start_control({});
  EXPECT_TRUE(control->wait_for(
      R"(mission/path 'two_arcs': 3 segments, 2\.70 m, 0 tags, largest \|curvature\| 2\.000 1/m)",
      std::chrono::seconds(5)));
  EXPECT_TRUE(control->wait_for(R"(tightest arc needs 0\.700 rad/s .* faster than V = 0\.250 m/s)",
                                std::chrono::seconds(1)));

  seg._buffer[2].curvature_1_m = kNaN;
  map->stamp_ns = cohelm::dds::now_ns();
  ASSERT_TRUE(w.write(map.get()));
  EXPECT_TRUE(
      control->wait_for("mission/path: dropping samples with non-finite segments", std::chrono::seconds(5)));
  EXPECT_EQ(control->count("largest \\|curvature\\|"), 1) << "the bad map was not taken";
  EXPECT_EQ(control->stop(), 0);
}

TEST(ControlInputs, CrossFieldConfigRejectionsExitWith2NamingTheKey) {
  struct Case {
    std::string set, needle;
  };
  const std::vector<Case> cases{
      {"stick_map.phi_deadband_rad=0.3", "stick_map.phi_deadband_rad"},  // > phi_max_rad / 2
      {"law.k2_1_m2=0", "law.k2_1_m2"},                                  // (0, 100]
      {"inputs.phi_input_max_rad=0.2", "inputs.phi_input_max_rad"},      // < phi_max_rad
      {"control.rate_hz=8", "control.rate_hz"},                          // 125 ms > 0.2 s / 2
      {"control.default_mode=auto", "control.default_mode"},
      {"control.max_rate_hz=40", "control.max_rate_hz"},    // below rate_hz = 50
      {"control.max_rate_hz=5000", "control.max_rate_hz"},  // [5, 2000]
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.set);
    auto [rc, out] = run("control " + c.set, {bin("control"), "--set", c.set});
    EXPECT_EQ(rc, 2) << out;
    EXPECT_NE(out.find(c.needle), std::string::npos) << out;
  }
}
