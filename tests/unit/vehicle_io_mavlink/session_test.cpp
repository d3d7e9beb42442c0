// ArduSub's stick semantics and their inverse, the velocity -> stick feed-forward and the
// GCS session (heartbeats, MANUAL_CONTROL pacing, commands with ACK and retries, link
// loss, other systems), all without sockets or clocks.
#include <gtest/gtest.h>

#include <cmath>
#include <variant>
#include <vector>

#include "services/vehicle_io/core/mavlink/ardusub.hpp"
#include "services/vehicle_io/core/mavlink/gcs_session.hpp"
#include "services/vehicle_io/core/mavlink/stick_map.hpp"
#include "services/vehicle_io/core/sim/thrusters.hpp"

namespace mav = cohelm::vehicle_io::mavlink;

namespace {
constexpr double kPi = 3.14159265358979323846;

template <class M>
mav::Frame frame_of(const M& m, std::uint8_t sysid = 1, std::uint8_t compid = 1) {
  mav::Frame f;
  f.sysid = sysid;
  f.compid = compid;
  f.msgid = M::kId;
  f.def = mav::find_message(M::kId);
  mav::Writer w(f.payload);
  m.pack(w);
  return f;
}

mav::Heartbeat vehicle_heartbeat(std::uint32_t mode, bool armed) {
  mav::Heartbeat hb;
  hb.type = mav::kMavTypeSubmarine;
  hb.autopilot = mav::kMavAutopilotArdupilotmega;
  hb.custom_mode = mode;
  hb.base_mode = static_cast<std::uint8_t>(mav::kMavModeFlagCustomModeEnabled | (armed ? 128 : 0));
  return hb;
}

struct Link {
  mav::GcsSession s;
  std::vector<mav::Outgoing> out;
  std::vector<mav::SessionEvent> ev;
  explicit Link(const mav::GcsParams& p = {}) : s(p) {}
  void tick(double t) { s.tick(t, out, ev); }
  template <class M>
  void recv(const M& m, double t, std::uint8_t sysid = 1, std::uint8_t compid = 1) {
    s.on_frame(frame_of(m, sysid, compid), t, ev);
  }
  std::vector<mav::CommandLong> commands() const {
    std::vector<mav::CommandLong> c;
    for (const auto& o : out)
      if (const auto* p = std::get_if<mav::CommandLong>(&o)) c.push_back(*p);
    return c;
  }
  template <class M>
  int count() const {
    int n = 0;
    for (const auto& o : out) n += std::holds_alternative<M>(o) ? 1 : 0;
    return n;
  }
  bool has_event(mav::SessionEvent::Kind k) const {
    for (const auto& e : ev)
      if (e.kind == k) return true;
    return false;
  }
  void ack(std::uint16_t command, double t, std::uint8_t result = mav::kResultAccepted) {
    mav::CommandAck a;
    a.command = command;
    a.result = result;
    recv(a, t);
  }
};

}  // namespace

TEST(ArduSubSticks, PulseThrustAndYawRateFollowArduSubsScaling) {
  const mav::ArduSubInputParams p;  // gain 0.5, ACRO_YAW_P 4.5, dead zone 40 us
  EXPECT_EQ(mav::pwm_from_stick(1000, 0.5), 1700);
  EXPECT_EQ(mav::pwm_from_stick(-1000, 0.5), 1300);
  EXPECT_EQ(mav::pwm_from_stick(1000, 1.0), 1900);
  EXPECT_EQ(mav::pwm_from_stick(0, 0.5), 1500);
  EXPECT_DOUBLE_EQ(mav::thrust_fraction_from_stick(1000, p), 0.5);
  EXPECT_DOUBLE_EQ(mav::thrust_fraction_from_stick(-500, p), -0.25);
  // Full yaw stick at gain 0.5: 200 us - 40 us dead zone -> 4500 * 160 / 360 = 2000 cdeg
  // stick angle, times 4.5 = 9000 cdeg/s = 90 deg/s.
  EXPECT_NEAR(mav::yaw_rate_cw_from_stick(1000, p), 90.0 * kPi / 180.0, 1e-12);
  EXPECT_NEAR(mav::yaw_rate_cw_from_stick(-1000, p), -90.0 * kPi / 180.0, 1e-12);
  EXPECT_EQ(mav::yaw_rate_cw_from_stick(200, p), 0.0);  // 40 us: inside the dead zone
  mav::ArduSubInputParams full = p;
  full.js_gain = 1.0;
  EXPECT_NEAR(mav::max_yaw_rate(full), 202.5 * kPi / 180.0, 1e-12);
}

TEST(ArduSubSticks, InversesHitTheDemandWithinOnePulse) {
  const mav::ArduSubInputParams p;
  const double per_us = 4500.0 / 360.0 * 4.5 * kPi / 18000.0;  // rad/s per us beyond the dead zone
  for (double w = -1.6; w <= 1.6; w += 0.01) {
    const std::int16_t r = mav::stick_for_yaw_rate_cw(w, p);
    const double got = mav::yaw_rate_cw_from_stick(r, p);
    const double want = std::clamp(w, -mav::max_yaw_rate(p), mav::max_yaw_rate(p));
    EXPECT_NEAR(got, want, 1.01 * per_us) << "w " << w << " stick " << r;
  }
  for (double f = -0.6; f <= 0.6; f += 0.001) {
    const double got = mav::thrust_fraction_from_stick(mav::stick_for_thrust_fraction(f, p), p);
    EXPECT_NEAR(got, std::clamp(f, -0.5, 0.5), 1.0 / 400.0 + 1e-12) << f;
  }
  EXPECT_EQ(mav::stick_for_yaw_rate_cw(std::nan(""), p), 0);
  EXPECT_EQ(mav::stick_for_thrust_fraction(INFINITY, p), 0);
}

TEST(StickMap, FeedForwardInvertsTheDampingAndFlipsToMavlinkAxes) {
  const mav::FeedForwardParams ff;
  const mav::ArduSubInputParams p;
  mav::StickInput in;
  EXPECT_EQ(mav::sticks_for(in, ff, p, 1).x, 0);
  const auto n = mav::sticks_for(in, ff, p, 1);
  EXPECT_EQ(n.y, 0);
  EXPECT_EQ(n.r, 0);
  EXPECT_EQ(n.z, 500);
  EXPECT_EQ(n.target, 1);

  in.v_xi_m_s = 0.2;
  in.v_eta_m_s = 0.1;    // left
  in.omega_rad_s = 0.5;  // counter-clockwise
  const auto m = mav::sticks_for(in, ff, p, 1);
  // Damping, and in the turn the Coriolis terms -m_v v r (surge) and +m_u u r (sway).
  const double fx = (4.03 * 0.2 + 18.18 * 0.04 - 24.2 * 0.1 * 0.5) / ff.max_surge_n;
  EXPECT_NEAR(mav::thrust_fraction_from_stick(m.x, p), fx, 1.0 / 400.0);
  const double fy = (6.22 * 0.1 + 21.66 * 0.01 + 17.0 * 0.2 * 0.5) / ff.max_sway_n;
  EXPECT_NEAR(mav::thrust_fraction_from_stick(m.y, p), -fy, 1.0 / 400.0);  // MAVLink y is right
  EXPECT_LT(m.y, 0);
  EXPECT_LT(m.r, 0);  // MAVLink r is clockwise
  EXPECT_NEAR(-mav::yaw_rate_cw_from_stick(m.r, p), 0.5, 0.01);

  in.v_xi_m_s = -0.3;
  EXPECT_LT(mav::sticks_for(in, ff, p, 1).x, 0);
  in.v_xi_m_s = std::nan("");
  EXPECT_EQ(mav::sticks_for(in, ff, p, 1).x, 0);
}

TEST(StickMap, DepthDemandClimbsWhenTooDeepAndIsNeutralOtherwise) {
  const mav::FeedForwardParams ff;
  const mav::ArduSubInputParams p;
  mav::StickInput in;
  in.depth_known = true;
  in.depth_m = 1.2;
  in.depth_target_m = 1.0;
  EXPECT_GT(mav::sticks_for(in, ff, p, 1).z, 500);  // climb
  in.depth_target_m = 1.5;
  EXPECT_LT(mav::sticks_for(in, ff, p, 1).z, 500);  // descend
  in.depth_target_m = 1.21;
  EXPECT_EQ(mav::sticks_for(in, ff, p, 1).z, 500);  // within the band
  in.depth_target_m = -1.0;
  EXPECT_EQ(mav::sticks_for(in, ff, p, 1).z, 500);  // hold
  in.depth_target_m = 5.0;
  EXPECT_EQ(mav::sticks_for(in, ff, p, 1).z, 500 - 300);  // limited
  in.depth_known = false;
  EXPECT_EQ(mav::sticks_for(in, ff, p, 1).z, 500);
}

TEST(StickMap, DefaultThrustLimitsAreTheSimulatorsLargestPureSurgeAndSway) {
  // The feed-forward must invert the simulated vehicle: X_max and Y_max are what the sim's
  // four thrusters can push straight ahead and sideways.
  const cohelm::vehicle_io::sim::ThrustAllocator alloc;
  const auto a = alloc.allocate({1000.0, 0.0, 0.0});
  EXPECT_NEAR(a.achieved.x_n, mav::FeedForwardParams{}.max_surge_n, 0.05);
  const auto b = alloc.allocate({0.0, 1000.0, 0.0});
  EXPECT_NEAR(b.achieved.y_n, mav::FeedForwardParams{}.max_sway_n, 0.05);
}

TEST(GcsSession, HeartbeatAndManualControlArePacedAndNeverSilent) {
  Link r;
  for (int i = 0; i <= 100; ++i) r.tick(i * 0.01);  // 1 s at a 100 Hz step
  EXPECT_EQ(r.count<mav::Heartbeat>(), 2);          // t = 0 and t = 1
  EXPECT_GE(r.count<mav::ManualControl>(), 50);     // 50 Hz; the slot at t = 1 may fall just after
  EXPECT_LE(r.count<mav::ManualControl>(), 51);
  const auto& hb = std::get<mav::Heartbeat>(r.out.front());
  EXPECT_EQ(hb.type, mav::kMavTypeGcs);
  EXPECT_EQ(hb.autopilot, mav::kMavAutopilotInvalid);
  for (const auto& o : r.out)
    if (const auto* m = std::get_if<mav::ManualControl>(&o)) {
      EXPECT_EQ(m->target, 1);
      EXPECT_EQ(m->z, 500);
    }
  EXPECT_TRUE(r.commands().empty());  // nothing before the vehicle is heard
}

TEST(GcsSession, OnConnectRequestsStreamsSetsModeAndArmsOneCommandAtATime) {
  Link r;
  r.s.set_arm_wanted(true);
  r.tick(0.0);
  r.recv(vehicle_heartbeat(19, false), 0.05);
  EXPECT_TRUE(r.has_event(mav::SessionEvent::Kind::kLinkUp));
  double t = 0.1;
  std::vector<std::uint16_t> sent;
  for (int i = 0; i < 5; ++i, t += 0.05) {
    r.out.clear();
    r.tick(t);
    const auto c = r.commands();
    ASSERT_EQ(c.size(), 1u) << "step " << i;
    EXPECT_EQ(c[0].target_system, 1);
    EXPECT_EQ(c[0].confirmation, 0);
    sent.push_back(c[0].command);
    if (c[0].command == mav::kCmdSetMessageInterval) {
      EXPECT_GT(c[0].param[1], 0.0f);
    }
    if (c[0].command == mav::kCmdDoSetMode) {
      EXPECT_EQ(c[0].param[1], 2.0f);
    }
    if (c[0].command == mav::kCmdComponentArmDisarm) {
      EXPECT_EQ(c[0].param[0], 1.0f);
    }
    r.out.clear();
    r.tick(t + 0.01);
    EXPECT_TRUE(r.commands().empty()) << "waits for the ACK";
    r.ack(c[0].command, t + 0.02);
  }
  const std::vector<std::uint16_t> want = {mav::kCmdSetMessageInterval, mav::kCmdSetMessageInterval,
                                           mav::kCmdSetMessageInterval, mav::kCmdDoSetMode,
                                           mav::kCmdComponentArmDisarm};
  EXPECT_EQ(sent, want);
  r.out.clear();
  r.tick(t + 1.0);
  EXPECT_TRUE(r.commands().empty());
}

// The heartbeats before the vehicle was heard went nowhere (udpin): the vehicle hears one
// at once on connecting, ahead of the arming, not up to a period later.
TEST(GcsSession, AHeartbeatGoesOutOnConnectingAheadOfTheCommands) {
  Link r;
  r.s.set_arm_wanted(true);
  r.tick(0.0);
  r.recv(vehicle_heartbeat(2, false), 0.3);
  r.out.clear();
  r.tick(0.31);
  ASSERT_FALSE(r.out.empty());
  EXPECT_TRUE(std::holds_alternative<mav::Heartbeat>(r.out.front())) << "the heartbeat first";
  EXPECT_EQ(r.count<mav::Heartbeat>(), 1);
  EXPECT_EQ(r.commands().size(), 1u);
  // Then paced from there: the next one a period later, not at the old phase (t = 1).
  r.out.clear();
  for (int i = 32; i <= 130; ++i) r.tick(i * 0.01);
  EXPECT_EQ(r.count<mav::Heartbeat>(), 0);
  r.tick(1.315);
  EXPECT_EQ(r.count<mav::Heartbeat>(), 1);
}

// One already went out after the vehicle's first frame (it learned the address from an
// ATTITUDE ahead of the heartbeat): no second one back to back, the period is kept (seen: two
// 10 ms apart, which a rate check over three seconds read as 1.33 Hz).
TEST(GcsSession, NoSecondHeartbeatOnConnectingWhenOneReachedTheVehicle) {
  Link r;
  r.tick(0.0);
  mav::Attitude att;
  r.recv(att, 1.0);  // received in the step whose tick sends the heartbeat: before it
  r.out.clear();
  r.tick(1.0);
  EXPECT_EQ(r.count<mav::Heartbeat>(), 1) << "the scheduled one, after the vehicle was heard";
  r.recv(vehicle_heartbeat(2, false), 1.01);
  r.out.clear();
  for (int i = 102; i <= 199; ++i) r.tick(i * 0.01);
  EXPECT_EQ(r.count<mav::Heartbeat>(), 0);
  r.tick(2.0);
  EXPECT_EQ(r.count<mav::Heartbeat>(), 1);
  // After a link loss the vehicle may answer from elsewhere: the rule starts over.
  r.out.clear();
  for (int i = 201; i <= 600; ++i) r.tick(i * 0.01);  // link lost at 4.01 s (3 s timeout)
  ASSERT_TRUE(r.has_event(mav::SessionEvent::Kind::kLinkLost));
  r.recv(vehicle_heartbeat(2, false), 6.005);
  r.out.clear();
  r.tick(6.01);
  EXPECT_EQ(r.count<mav::Heartbeat>(), 1) << "the last one (6.0) went out before the vehicle was heard";
}

TEST(GcsSession, UnacknowledgedCommandIsRetriedWithConfirmationThenGivenUp) {
  mav::GcsParams p;
  p.attitude_hz = 0;
  p.pressure_hz = 0;
  p.sys_status_hz = 0;
  p.max_retries = 2;
  Link r(p);
  r.recv(vehicle_heartbeat(19, false), 0.0);
  std::vector<int> confirmations;
  for (int i = 1; i <= 300; ++i) {
    r.out.clear();
    r.tick(i * 0.01);
    for (const auto& c : r.commands()) confirmations.push_back(c.confirmation);
    if (i % 100 == 0) r.recv(vehicle_heartbeat(19, false), i * 0.01);  // keep the link up
  }
  EXPECT_EQ(confirmations, (std::vector<int>{0, 1, 2}));  // the mode command, 1 + 2 retries
  EXPECT_TRUE(r.has_event(mav::SessionEvent::Kind::kCommandFailed));
  EXPECT_EQ(r.s.commands_failed(), 1u);
}

TEST(GcsSession, WrongAcksAreIgnoredAndRefusalsReported) {
  mav::GcsParams p;
  p.attitude_hz = p.pressure_hz = p.sys_status_hz = 0;
  Link r(p);
  r.recv(vehicle_heartbeat(19, false), 0.0);
  r.tick(0.01);
  ASSERT_EQ(r.commands().size(), 1u);
  r.ack(mav::kCmdComponentArmDisarm, 0.02);  // not the pending command
  mav::CommandAck other;
  other.command = mav::kCmdDoSetMode;
  other.target_system = 254;  // for another GCS
  r.recv(other, 0.03);
  EXPECT_FALSE(r.has_event(mav::SessionEvent::Kind::kCommandAccepted));
  r.ack(mav::kCmdDoSetMode, 0.04, mav::kResultDenied);
  EXPECT_TRUE(r.has_event(mav::SessionEvent::Kind::kCommandFailed));
}

TEST(GcsSession, VehicleSideDisarmIsReportedAndNotUndone) {
  mav::GcsParams p;
  p.attitude_hz = p.pressure_hz = p.sys_status_hz = 0;
  p.set_mode = false;
  Link r(p);
  r.s.set_arm_wanted(true);
  r.recv(vehicle_heartbeat(2, true), 0.0);  // already armed: nothing to send
  r.tick(0.01);
  EXPECT_TRUE(r.commands().empty());
  EXPECT_TRUE(r.s.vehicle().armed);
  r.recv(vehicle_heartbeat(2, false), 1.0);  // its pilot-input failsafe, say
  EXPECT_TRUE(r.has_event(mav::SessionEvent::Kind::kArmedChanged));
  EXPECT_FALSE(r.s.vehicle().armed);
  for (int i = 0; i < 100; ++i) r.tick(1.0 + i * 0.01);
  EXPECT_TRUE(r.commands().empty()) << "never re-armed behind the operator's back";
  r.s.set_arm_wanted(false);
  r.s.set_arm_wanted(true);  // the operator re-arms: DISARM then ARM
  std::vector<float> sent;
  for (int i = 0; i < 3; ++i) {
    r.out.clear();
    r.tick(3.0 + i * 0.01);
    for (const auto& c : r.commands()) {
      sent.push_back(c.param[0]);
      r.ack(c.command, 3.0 + i * 0.01);
    }
  }
  EXPECT_EQ(sent, (std::vector<float>{0.0f, 1.0f}));
}

TEST(GcsSession, OtherSystemsAndComponentsNeverSetTheState) {
  Link r;
  r.recv(vehicle_heartbeat(2, true), 0.0, 2);  // a second vehicle
  EXPECT_FALSE(r.s.link_up());
  EXPECT_TRUE(r.has_event(mav::SessionEvent::Kind::kForeignSystem));
  mav::Heartbeat cam = vehicle_heartbeat(0, true);
  cam.type = 30;
  r.recv(cam, 0.0, 1, 100);  // camera manager of our vehicle
  EXPECT_FALSE(r.s.link_up());
  mav::ManualControl pilot;
  r.recv(pilot, 0.0, 254);  // another GCS
  EXPECT_EQ(r.s.foreign_frames(), 2u);
  r.recv(vehicle_heartbeat(2, false), 0.1);
  EXPECT_TRUE(r.s.link_up());
  EXPECT_FALSE(r.s.vehicle().armed);
}

TEST(GcsSession, LinkLossAndReconnection) {
  Link r;
  r.recv(vehicle_heartbeat(2, false), 0.0);
  r.tick(2.9);
  EXPECT_TRUE(r.s.link_up());
  r.tick(3.1);
  EXPECT_FALSE(r.s.link_up());
  EXPECT_TRUE(r.has_event(mav::SessionEvent::Kind::kLinkLost));
  EXPECT_NEAR(r.s.link_age_s(3.1), 3.1, 1e-12);
  r.out.clear();
  r.recv(vehicle_heartbeat(2, false), 5.0);
  r.tick(5.01);
  ASSERT_EQ(r.commands().size(), 1u);
  EXPECT_EQ(r.commands()[0].command, mav::kCmdSetMessageInterval);  // streams requested again
}

TEST(GcsSession, TelemetryIsKeptWithReceiveTimes) {
  Link r;
  mav::Attitude a;
  a.yaw = 1.0f;
  r.recv(a, 0.5);
  mav::ScaledPressure2 sp;
  sp.press_abs = 1100.0f;
  r.recv(sp, 0.6);
  EXPECT_FLOAT_EQ(r.s.vehicle().attitude.yaw, 1.0f);
  EXPECT_DOUBLE_EQ(r.s.vehicle().attitude_s, 0.5);
  EXPECT_DOUBLE_EQ(r.s.vehicle().pressure_s, 0.6);
}

TEST(GcsSession, ReconnectionDoesNotReArmAVehicleThatDisarmedMeanwhile) {
  mav::GcsParams p;
  p.attitude_hz = p.pressure_hz = p.sys_status_hz = 0;
  p.set_mode = false;
  Link r(p);
  r.s.set_arm_wanted(true);
  r.recv(vehicle_heartbeat(2, false), 0.0);
  r.tick(0.01);
  ASSERT_EQ(r.commands().size(), 1u);  // the first connection arms
  r.ack(mav::kCmdComponentArmDisarm, 0.02);
  r.recv(vehicle_heartbeat(2, true), 0.5);
  r.tick(4.0);  // link lost; meanwhile the vehicle's GCS failsafe disarms it
  EXPECT_FALSE(r.s.link_up());
  r.out.clear();
  r.recv(vehicle_heartbeat(2, false), 6.0);
  for (int i = 0; i < 100; ++i) r.tick(6.0 + i * 0.01);
  EXPECT_TRUE(r.commands().empty());
}

TEST(GcsSession, ThePilotsRequestIsSentEvenWhenTheWishIsUnchangedAndADisarmGoesFirst) {
  mav::GcsParams p;
  p.set_mode = false;  // three interval commands queue on connection
  Link r(p);
  r.s.set_arm_wanted(true);
  r.recv(vehicle_heartbeat(2, true), 0.0);
  r.recv(vehicle_heartbeat(2, false), 0.5);  // disarmed on its own side
  r.s.request_arm(true);                     // the wish was already "armed": sent all the same
  r.s.request_arm(false);                    // replaced before it went out, and first in line
  r.out.clear();
  r.tick(0.6);
  auto c = r.commands();
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].command, mav::kCmdComponentArmDisarm);
  EXPECT_EQ(c[0].param[0], 0.0f) << "DISARM ahead of the queued interval commands";
  r.ack(c[0].command, 0.61);
  int arm_disarm = 0;
  for (int i = 0; i < 10; ++i) {
    r.out.clear();
    r.tick(0.7 + i * 0.01);
    for (const auto& x : r.commands()) {
      arm_disarm += x.command == mav::kCmdComponentArmDisarm ? 1 : 0;
      r.ack(x.command, 0.7 + i * 0.01);
    }
  }
  EXPECT_EQ(arm_disarm, 0) << "the superseded ARM is not sent";
  r.s.request_arm(true);  // re-arm: ARM again although the last wish (true) was unchanged before
  r.out.clear();
  r.tick(1.0);
  c = r.commands();
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].param[0], 1.0f);
  r.ack(c[0].command, 1.01, mav::kResultDenied);  // the vehicle refuses: reported, not retried
  EXPECT_TRUE(r.has_event(mav::SessionEvent::Kind::kCommandFailed));
}

TEST(GcsSession, ADisarmAskedWhileTheLinkIsDownIsSentWhenItComesBack) {
  mav::GcsParams p;
  p.attitude_hz = p.pressure_hz = p.sys_status_hz = 0;
  p.set_mode = false;
  Link r(p);
  r.s.set_arm_wanted(true);
  r.recv(vehicle_heartbeat(2, true), 0.0);
  r.tick(4.0);  // link lost (3 s)
  ASSERT_FALSE(r.s.link_up());
  r.s.request_arm(false);
  r.out.clear();
  r.tick(4.1);
  EXPECT_TRUE(r.commands().empty()) << "nowhere to send";
  r.recv(vehicle_heartbeat(2, true), 5.0);  // back, still armed
  r.out.clear();
  r.tick(5.01);
  const auto c = r.commands();
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].command, mav::kCmdComponentArmDisarm);
  EXPECT_EQ(c[0].param[0], 0.0f);
}
