// The real haptic_console process with the simulated stick and no hand on it: guidance from
// a separate publisher process pulls the stick to phi_d and operator/input carries it at
// 100 Hz; when that publisher is killed with SIGKILL only the centring remains; TRIAL_START
// switches the mode request; non-finite guidance is dropped.
#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "tests/integration/haptic_console/console_bus.hpp"

using namespace cohelm;
using namespace cohelm::testing;

namespace {

// Defaults of deploy/config/haptic_console.yaml the bounds below rest on.
constexpr double kGuidanceTimeoutS = 0.1;
constexpr double kFadeTimeS = 0.25;

std::unique_ptr<Process> guidance_publisher(const std::string& json) {
  return std::make_unique<Process>(
      "guidance", std::vector<std::string>{bin("cohelm-topic"), "pub", "control/guidance", "--rate", "50",
                                           "--json", json});
}

void publish_trial_start(dds::Writer<EventMsg>& w, std::uint32_t index, const char* mode, int participant,
                         const char* detail) {
  EventMsg e{};
  e.stamp_ns = dds::now_ns();
  e.kind = cohelm_mission_EVENT_TRIAL_START;
  e.trial_index = index;
  e.participant = participant;
  std::snprintf(e.mode, sizeof e.mode, "%s", mode);
  std::snprintf(e.detail, sizeof e.detail, "%s", detail);
  ASSERT_TRUE(w.write(e));
}

}  // namespace

TEST(HapticConsoleNode, GuidancePullsTheStickAt100HzAndAKilledWriterLeavesOnlyCentring) {
  auto console = start_console({"--hand", "none"});
  ASSERT_TRUE(console);
  dds::Participant pp(dds::resolve_domain(std::nullopt));
  ConsoleBus bus(pp);
  ASSERT_TRUE(bus.wait_input([](const InputMsg&) { return true; }, 10.0)) << "no operator/input";

  // Centred, manual, device ok, at 100 Hz with no sample lost.
  const double t0 = now_s();
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const auto idle = bus.inputs_since(t0);
  ASSERT_GT(idle.size(), 150u);
  const double rate_hz = static_cast<double>(idle.size() - 1) / (idle.back().t_s - idle.front().t_s);
  std::printf("operator/input rate %.2f Hz over %zu samples\n", rate_hz, idle.size());
  EXPECT_NEAR(rate_hz, 100.0, 3.0);
  for (std::size_t i = 1; i < idle.size(); ++i)
    ASSERT_EQ(idle[i].msg.seq, idle[i - 1].msg.seq + 1) << "seq gap";
  const InputMsg& m0 = idle.back().msg;
  EXPECT_EQ(m0.phi_y_rad, 0.0);
  EXPECT_EQ(m0.mode_request, cohelm_input_MODE_REQUEST_MC);
  EXPECT_TRUE(m0.device_ok);
  EXPECT_EQ(m0.stick_x, 0.0);

  // Guidance from another process: active, phi_d = 0.2 rad, control's default gains.
  auto pub = guidance_publisher(
      R"({"phi_d_rad": 0.2, "kp_n_rad": 4.0, "kd_n_s_rad": 0.1, "active": true, "blend": 1.0})");
  const double t_pub = now_s();
  ASSERT_TRUE(console->wait_for("guidance fresh", std::chrono::seconds(10)));
  std::this_thread::sleep_for(std::chrono::seconds(3));
  const auto pulled = bus.inputs_since(t_pub);
  double t_move = -1.0, t_settled = -1.0;
  for (const auto& s : pulled) {
    if (t_move < 0.0 && s.msg.phi_y_rad > 0.002) t_move = s.t_s;
    if (std::abs(s.msg.phi_y_rad - 0.2) > 0.004) {
      t_settled = -1.0;  // outside the 2 % band: not settled yet
    } else if (t_settled < 0.0) {
      t_settled = s.t_s;
    }
  }
  ASSERT_GT(t_move, 0.0) << "the stick never moved";
  ASSERT_GT(t_settled, 0.0) << "not within 2 % of phi_d at the end: " << pulled.back().msg.phi_y_rad;
  std::printf(
      "moved %.3f s after the publisher started, within 2 %% of phi_d %.3f s after it moved; final %.5f "
      "rad\n",
      t_move - t_pub, t_settled - t_move, pulled.back().msg.phi_y_rad);
  // Measured 0.31 s with control's gains and the 0.25 s fade-in (the core: 0.305 s for the step).
  EXPECT_LT(t_settled - t_move, 1.0);
  EXPECT_NEAR(pulled.back().msg.phi_y_rad, 0.2, 1e-3);
  EXPECT_TRUE(pulled.back().msg.device_ok);
  EXPECT_EQ(pulled.back().msg.hand_force_n, 0.0) << "no hand";

  // The publisher dies without a goodbye: its last sample goes stale, the guidance fades
  // out and the centring spring brings the stick back.
  pub->signal(SIGKILL);
  const double t_kill = now_s();
  ASSERT_TRUE(console->wait_for("guidance stale or absent: centring only", std::chrono::seconds(5)));
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const auto released = bus.inputs_since(t_kill);
  double t_centred = -1.0;
  for (const auto& s : released) {
    if (s.t_s < t_kill + 0.05) {
      EXPECT_GT(s.msg.phi_y_rad, 0.19) << "held while the last sample is fresh";
    }
    if (t_centred < 0.0 && std::abs(s.msg.phi_y_rad) < 0.01) t_centred = s.t_s;
  }
  ASSERT_GT(t_centred, 0.0) << "not centred: " << released.back().msg.phi_y_rad;
  std::printf("centred (|phi| < 0.01 rad) %.3f s after SIGKILL of the guidance writer\n", t_centred - t_kill);
  // Measured 0.44 s: the timeout, the fade and the centring spring's settling.
  EXPECT_LT(t_centred - t_kill, kGuidanceTimeoutS + kFadeTimeS + 0.6);
  EXPECT_LT(std::abs(released.back().msg.phi_y_rad), 2e-3);
  EXPECT_TRUE(console->running());
}

TEST(HapticConsoleNode, TrialStartSwitchesTheModeRequest) {
  auto console = start_console({"--hand", "none"});
  ASSERT_TRUE(console);
  dds::Participant pp(dds::resolve_domain(std::nullopt));
  ConsoleBus bus(pp);
  dds::Writer<EventMsg> events(pp, "trial/event", dds::Profile::Latched, dds::QosConfig{});
  ASSERT_TRUE(
      bus.wait_input([](const InputMsg& m) { return m.mode_request == cohelm_input_MODE_REQUEST_MC; }, 10.0))
      << "the configured default mode first";

  publish_trial_start(events, 1, "CC", 3, "population_seed=7 trial_seed=99");
  EXPECT_TRUE(
      bus.wait_input([](const InputMsg& m) { return m.mode_request == cohelm_input_MODE_REQUEST_CC; }, 3.0));
  EXPECT_TRUE(console->wait_for("trial 1 \\(CC\\) started: participant 3, population seed 7, trial seed 99",
                                std::chrono::seconds(3)));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(bus.last_input()->msg.mode_request, cohelm_input_MODE_REQUEST_CC) << "from then on";

  publish_trial_start(events, 2, "MC", 3, "population_seed=7 trial_seed=100");
  EXPECT_TRUE(
      bus.wait_input([](const InputMsg& m) { return m.mode_request == cohelm_input_MODE_REQUEST_MC; }, 3.0));

  // A malformed start changes nothing and says why.
  publish_trial_start(events, 3, "XX", 0, "seeds unknown");
  EXPECT_TRUE(console->wait_for("mode 'XX' is not MC or CC", std::chrono::seconds(3)));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(bus.last_input()->msg.mode_request, cohelm_input_MODE_REQUEST_MC);
  EXPECT_TRUE(console->running());
}

TEST(HapticConsoleNode, NonFiniteGuidanceIsDroppedAndNotRendered) {
  auto console = start_console({"--hand", "none"});
  ASSERT_TRUE(console);
  dds::Participant pp(dds::resolve_domain(std::nullopt));
  ConsoleBus bus(pp);
  auto pub = guidance_publisher(
      R"({"phi_d_rad": "nan", "kp_n_rad": 4.0, "kd_n_s_rad": 0.1, "active": true, "blend": 1.0})");
  EXPECT_TRUE(
      console->wait_for("control/guidance: dropping samples: non-finite field", std::chrono::seconds(10)));
  const double t = now_s();
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const auto s = bus.inputs_since(t);
  ASSERT_GT(s.size(), 80u);
  for (const auto& x : s) ASSERT_EQ(x.msg.phi_y_rad, 0.0);
  EXPECT_TRUE(console->running());
  // One line per burst, not one per sample (50 samples arrived).
  int lines = 0;
  for (const auto& l : console->lines()) lines += l.find("dropping samples") != std::string::npos ? 1 : 0;
  EXPECT_EQ(lines, 1);
}

TEST(HapticConsoleNode, GuidanceOutsideTheSharedRangesIsDroppedNamingTheField) {
  // The sample control used to send across a shaped tether: blend 2e-15 above 1
  // (common/stickmap/guidance_range.hpp is the one definition of the ranges).
  auto console = start_console({"--hand", "none"});
  ASSERT_TRUE(console);
  dds::Participant pp(dds::resolve_domain(std::nullopt));
  ConsoleBus bus(pp);
  auto pub = guidance_publisher(
      R"({"phi_d_rad": 0.2, "kp_n_rad": 4.0, "kd_n_s_rad": 0.1, "active": true, "blend": 1.0000000000000022})");
  EXPECT_TRUE(
      console->wait_for("control/guidance: dropping samples: out-of-range blend", std::chrono::seconds(10)));
  const double t = now_s();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const auto s = bus.inputs_since(t);
  ASSERT_GT(s.size(), 40u);
  for (const auto& x : s) ASSERT_EQ(x.msg.phi_y_rad, 0.0) << "the dropped guidance is not rendered";
  EXPECT_TRUE(console->running());
}
