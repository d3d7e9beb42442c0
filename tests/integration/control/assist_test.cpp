// The assistance of the real control process over DDS: why it is off (invalid path,
// stale path, manual mode) as published in control/status, and what it commands when the
// path is seen to the vehicle's left. Expected numbers come from the pure core with the
// default parameters, so a field swapped, a sign flipped or a value dropped between DDS
// and the core shows up as a mismatch.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "services/control/core/control_core.hpp"
#include "services/control/core/stick_map.hpp"
#include "tests/integration/control/control_bus.hpp"

using namespace cohelm::testing;
namespace ctl = cohelm::control;

namespace {

constexpr double kPeriodS = 0.02;
constexpr double kTransportS = 0.03;  // see deadman_test.cpp
constexpr double kTol = 1e-12;        // the node only copies doubles: any difference is a bug

const ctl::ControlParams kDefaults{};

bool reason_is(const StatusMsg& s, cohelm_control_AssistReason r) { return s.reason == r; }

// CC with operator input and vehicle state running, blended in on the given path (the
// status echoes its errors).
void engage(ControlBus& bus, const PathMsg& path, double speed_m_s) {
  bus.feed_vehicle(true);
  bus.feed_path(path);
  bus.feed_operator(operator_input(speed_m_s, 0.0, cohelm_input_MODE_REQUEST_CC));
  ASSERT_TRUE(bus.wait_until(
      [&](const CommandMsg& c, const StatusMsg& s, const GuidanceMsg& g) {
        return reason_is(s, cohelm_control_ASSIST_ACTIVE) && s.blend == 1.0 && g.blend == 1.0 &&
               s.e2_m == path.e2_m && s.e3_rad == path.e3_rad && c.v_xi_m_s != 0.0;
      },
      10.0, now_s()))
      << "the assistance did not engage and blend in";
}

}  // namespace

TEST(ControlAssist, InvalidThenStalePathTurnsTheAssistanceOffWithItsReason) {
  // issue 15: the water current compensation is held through a stale path for
  // law.drift_hold_s (10 s by default); 1 s here, so that its end is seen too.
  auto control = start_control({"control.default_mode=cc", "law.drift_hold_s=1"});
  ControlBus bus;
  bus.feed_vehicle(true);
  bus.feed_operator(operator_input(0.2, 0.0));
  bus.feed_path(path_observation(false));
  ASSERT_TRUE(
      bus.wait_until([](const CommandMsg&, const StatusMsg& s,
                        const GuidanceMsg&) { return reason_is(s, cohelm_control_ASSIST_PATH_INVALID); },
                     10.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  {
    const auto c = bus.last_command();
    const auto s = bus.last_status();
    const auto g = bus.last_guidance();
    ASSERT_TRUE(c && s && g);
    EXPECT_EQ(s->msg.mode, cohelm_control_MODE_CC) << "control.default_mode=cc";
    EXPECT_FALSE(s->msg.assist_active);
    EXPECT_EQ(s->msg.reason, cohelm_control_ASSIST_PATH_INVALID);
    EXPECT_FALSE(g->msg.active);
    EXPECT_EQ(g->msg.kp_n_rad, 0.0);
    EXPECT_EQ(c->msg.v_xi_m_s, 0.2) << "off: MC-like translation at V";
    EXPECT_EQ(c->msg.v_eta_m_s, 0.0);
    EXPECT_EQ(c->msg.mode, cohelm_control_MODE_CC);
  }

  // A valid path engages it ...
  bus.feed_path(path_observation(true, 0.1, 0.0, 0.0));
  ASSERT_TRUE(
      bus.wait_until([](const CommandMsg& c, const StatusMsg& s,
                        const GuidanceMsg& g) { return s.assist_active && g.active && c.v_eta_m_s > 0.0; },
                     5.0));
  // ... and a path that stops coming turns it off as stale within path_timeout_s + a cycle.
  bus.feed_path(std::nullopt);
  std::this_thread::sleep_for(std::chrono::milliseconds(40));  // the feeder's last tick is over
  const double t_last = bus.last_path_write_s();
  ASSERT_TRUE(
      bus.wait_until([](const CommandMsg&, const StatusMsg& s,
                        const GuidanceMsg&) { return reason_is(s, cohelm_control_ASSIST_PATH_STALE); },
                     3.0, t_last));
  double t_stale = -1.0;
  for (const auto& s : bus.statuses_since(t_last)) {
    if (reason_is(s.msg, cohelm_control_ASSIST_PATH_STALE)) {
      t_stale = s.t_s;
      break;
    }
  }
  std::printf("path stopped: PATH_STALE %.1f ms after the last observation (timeout %.0f ms)\n",
              (t_stale - t_last) * 1e3, kDefaults.path_timeout_s * 1e3);
  EXPECT_LE(t_stale - t_last, kDefaults.path_timeout_s + kPeriodS + kTransportS);
  EXPECT_GE(t_stale - t_last, kDefaults.path_timeout_s - kPeriodS - 0.01);
  const auto s = bus.last_status();
  ASSERT_TRUE(s);
  EXPECT_FALSE(s->msg.assist_active);
  // The guidance fades out over fade_out_s (0.3 s) and is then inactive. The current
  // estimate (adapted on e2 = 0.1 m: d' = -k_d e2 < 0, commanded as v_eta -= d > 0) stays
  // applied through the stale path for drift_hold_s, then fades out too.
  EXPECT_TRUE(
      bus.wait_until([](const CommandMsg& c, const StatusMsg&,
                        const GuidanceMsg& g) { return !g.active && g.blend == 0.0 && c.v_eta_m_s > 0.0; },
                     1.0));
  {
    // control/status carries the estimates (d' < 0 and w_y' < 0 on e2 > 0 at heading 0) and
    // the weight they are commanded with: the command of the same cycle (same stamp) is
    // V sin(beta) (the assistance fading out) minus what they add up to, weighted.
    int pairs = 0;
    const auto commands = bus.commands_since(t_last);
    for (const auto& st : bus.statuses_since(t_last)) {
      if (!reason_is(st.msg, cohelm_control_ASSIST_PATH_STALE)) continue;
      for (const auto& c : commands) {
        if (c.msg.stamp_ns != st.msg.stamp_ns) continue;
        ++pairs;
        EXPECT_LT(st.msg.drift_m_s, 0.0);
        EXPECT_LT(st.msg.current_y_m_s, 0.0);
        EXPECT_GT(st.msg.compensation_weight, 0.0);
        EXPECT_LE(st.msg.compensation_weight, 1.0);
        EXPECT_NEAR(c.msg.v_eta_m_s,
                    st.msg.speed_m_s * std::sin(st.msg.beta_rad) -
                        st.msg.compensation_weight * (st.msg.drift_m_s + st.msg.current_y_m_s),
                    1e-9);
      }
    }
    EXPECT_GT(pairs, 5);
  }
  EXPECT_TRUE(
      bus.wait_until([](const CommandMsg& c, const StatusMsg&,
                        const GuidanceMsg& g) { return !g.active && g.blend == 0.0 && c.v_eta_m_s == 0.0; },
                     3.0));
  EXPECT_EQ(control->stop(), 0);
}

TEST(ControlAssist, PathToTheLeftSlidesLeftAndGuidesTowardThePathHeading) {
  auto control = start_control({});  // starts in MC; the operator asks for CC
  ControlBus bus;
  constexpr double kV = 0.2;
  for (const double e3 : {0.15, -0.15}) {
    SCOPED_TRACE(e3);
    const PathMsg path = path_observation(true, 0.2, e3, 0.0);
    engage(bus, path, kV);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const auto c = bus.last_command();
    const auto s = bus.last_status();
    const auto g = bus.last_guidance();
    ASSERT_TRUE(c && s && g);

    const ctl::LawOutput law = ctl::path_following_law({0.2, e3, 0.0, kV}, kDefaults);
    const double phi_d = ctl::yaw_rate_to_stick(law.u_rad_s, kDefaults);
    std::printf("e2 0.2 m, e3 %+.2f rad: beta %.4f rad, v_eta %.4f m/s, u %+.4f rad/s, phi_d %+.4f rad\n", e3,
                s->msg.beta_rad, c->msg.v_eta_m_s, s->msg.u_rad_s, g->msg.phi_d_rad);
    // e2 > 0 (path on the left): translate left, toward it.
    EXPECT_GT(s->msg.beta_rad, 0.0);
    EXPECT_NEAR(s->msg.beta_rad, std::min(std::atan(kDefaults.alpha_1_m * 0.2), kDefaults.beta_max_rad),
                kTol);
    EXPECT_NEAR(s->msg.beta_rad, law.beta_rad, kTol);
    EXPECT_GT(c->msg.v_eta_m_s, 0.0);
    EXPECT_NEAR(c->msg.v_eta_m_s, kV * std::sin(s->msg.beta_rad), kTol);
    EXPECT_NEAR(c->msg.v_xi_m_s, kV * std::cos(s->msg.beta_rad), kTol);
    EXPECT_EQ(c->msg.omega_rad_s, 0.0) << "the vehicle turns with the stick (at 0), not with u";
    // The guidance pulls the stick to turn toward the path heading: left for e3 > 0.
    EXPECT_TRUE(g->msg.active);
    EXPECT_EQ(std::signbit(g->msg.phi_d_rad), e3 < 0.0);
    EXPECT_GT(std::abs(g->msg.phi_d_rad), kDefaults.phi_deadband_rad)
        << "beyond the dead band, so h(phi_d) != 0";
    EXPECT_NEAR(g->msg.phi_d_rad, phi_d, kTol);
    EXPECT_NEAR(s->msg.u_rad_s, law.u_rad_s, kTol);
    EXPECT_EQ(std::signbit(s->msg.u_rad_s), e3 < 0.0);
    EXPECT_NEAR(g->msg.kp_n_rad, kDefaults.guidance_kp_n_rad, kTol);
    EXPECT_NEAR(g->msg.kd_n_s_rad, kDefaults.guidance_kd_n_s_rad, kTol);
    EXPECT_NEAR(s->msg.e2_m, 0.2, kTol);
    EXPECT_NEAR(s->msg.e3_rad, e3, kTol);
    EXPECT_NEAR(s->msg.v0, ctl::lyapunov_value(0.2, e3, kDefaults), kTol);
    EXPECT_EQ(s->msg.mode, cohelm_control_MODE_CC);
    EXPECT_GT(s->msg.cycle_max_ms, 0.0);
    EXPECT_LT(s->msg.cycle_max_ms, kPeriodS * 1e3);
    EXPECT_EQ(s->msg.inputs_dropped, 0u);
  }
  // The path on the right (e2 < 0) translates right.
  engage(bus, path_observation(true, -0.3, 0.0, 0.0), kV);
  const auto c = bus.last_command();
  ASSERT_TRUE(c);
  EXPECT_LT(c->msg.v_eta_m_s, 0.0);
  EXPECT_EQ(control->stop(), 0);
}

TEST(ControlAssist, ManualModeIsTheStickAlone) {
  auto control = start_control({"control.default_mode=cc"});
  ControlBus bus;
  engage(bus, path_observation(true, 0.25, 0.1, 0.5), 0.2);

  // MODE_REQUEST_MC switches to MC; the request then goes back to NONE and MC stays.
  bus.feed_operator(operator_input(0.2, 0.0, cohelm_input_MODE_REQUEST_MC));
  ASSERT_TRUE(bus.wait_until(
      [](const CommandMsg& c, const StatusMsg& s, const GuidanceMsg&) {
        return s.mode == cohelm_control_MODE_MC && c.mode == cohelm_control_MODE_MC;
      },
      3.0));
  struct Case {
    double phi_y_rad;
    double omega_rad_s;  // h(phi_y) by hand where it is known exactly
  };
  const Case cases[] = {
      {0.35, kDefaults.omega_max_rad_s},   // phi_max: saturated
      {-0.5, -kDefaults.omega_max_rad_s},  // beyond phi_max
      {0.01, 0.0},                         // inside the dead band
      {0.15, ctl::stick_to_yaw_rate(0.15, kDefaults)},
      {-0.08, ctl::stick_to_yaw_rate(-0.08, kDefaults)},
  };
  for (const Case& k : cases) {
    SCOPED_TRACE(k.phi_y_rad);
    bus.feed_operator(operator_input(-0.15, k.phi_y_rad));
    const double t0 = now_s();
    ASSERT_TRUE(bus.wait_until(
        [&](const CommandMsg& c, const StatusMsg& s, const GuidanceMsg& g) {
          return c.omega_rad_s == k.omega_rad_s && c.v_xi_m_s == -0.15 && !g.active && s.blend == 0.0;
        },
        3.0, t0));
    const auto c = bus.last_command();
    const auto s = bus.last_status();
    const auto g = bus.last_guidance();
    ASSERT_TRUE(c && s && g);
    EXPECT_EQ(c->msg.v_eta_m_s, 0.0) << "no lateral motion in MC, even with the path 0.25 m to the left";
    EXPECT_EQ(c->msg.omega_rad_s, k.omega_rad_s);
    EXPECT_EQ(s->msg.reason, cohelm_control_ASSIST_MANUAL_MODE);
    EXPECT_EQ(s->msg.mode, cohelm_control_MODE_MC);
    EXPECT_EQ(g->msg.kp_n_rad, 0.0);
    EXPECT_EQ(g->msg.phi_d_rad, 0.0);
  }
  EXPECT_GT(ctl::stick_to_yaw_rate(0.15, kDefaults), 0.0);
  EXPECT_LT(ctl::stick_to_yaw_rate(0.15, kDefaults), kDefaults.omega_max_rad_s);
  EXPECT_EQ(control->stop(), 0);
}
