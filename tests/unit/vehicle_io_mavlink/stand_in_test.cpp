// The ArduSub stand-in's vehicle side (core/ardusub_sim) without sockets: the sysid gate,
// commands and ACKs, the pilot-input failsafe, and the physics behind the sticks, also
// closed with the backend's feed-forward (sticks_for): a velocity asked through MAVLink is
// the velocity the stand-in settles at.
#include <gtest/gtest.h>

#include <cmath>
#include <variant>
#include <vector>

#include "services/vehicle_io/core/ardusub_sim/stand_in.hpp"
#include "services/vehicle_io/core/mavlink/stick_map.hpp"

namespace mav = cohelm::vehicle_io::mavlink;
namespace as = cohelm::vehicle_io::ardusub_sim;

namespace {

template <class M>
mav::Frame frame_of(const M& m, std::uint8_t sysid = 255) {
  mav::Frame f;
  f.sysid = sysid;
  f.compid = 190;
  f.msgid = M::kId;
  f.def = mav::find_message(M::kId);
  mav::Writer w(f.payload);
  m.pack(w);
  return f;
}

struct Sub {
  as::StandIn v{as::StandInParams{}};
  std::vector<as::StandInOut> out;
  double t{0.0};
  std::uint8_t command(std::uint16_t cmd, float p1, float p2 = 0) {
    mav::CommandLong c;
    c.command = cmd;
    c.param[0] = p1;
    c.param[1] = p2;
    c.target_system = 1;
    out.clear();
    v.on_frame(frame_of(c), t, out);
    for (const auto& o : out)
      if (const auto* a = std::get_if<mav::CommandAck>(&o)) return a->result;
    return 255;
  }
  // Runs for s seconds at 100 Hz, sending `sticks` from sysid each step (none if sysid 0).
  void run(double s, const mav::ManualControl& sticks, std::uint8_t sysid = 255) {
    for (int i = 0; i < static_cast<int>(s * 100); ++i) {
      t += 0.01;
      if (sysid != 0) v.on_frame(frame_of(sticks, sysid), t, out);
      v.step(0.01, t, out);
    }
  }
};

mav::ManualControl sticks(std::int16_t x, std::int16_t r, std::int16_t z = 500) {
  mav::ManualControl m = mav::neutral_sticks(1);
  m.x = x;
  m.r = r;
  m.z = z;
  return m;
}

}  // namespace

TEST(StandIn, CommandsAreAcknowledgedAndGuidedIsDenied) {
  Sub s;
  EXPECT_EQ(s.v.mode(), 19u);
  EXPECT_FALSE(s.v.armed());
  EXPECT_EQ(s.command(mav::kCmdDoSetMode, 1, 4), mav::kResultDenied);
  EXPECT_EQ(s.command(mav::kCmdDoSetMode, 1, 2), mav::kResultAccepted);
  EXPECT_EQ(s.v.mode(), 2u);
  EXPECT_EQ(s.command(mav::kCmdComponentArmDisarm, 1), mav::kResultAccepted);
  EXPECT_TRUE(s.v.armed());
  EXPECT_EQ(s.command(mav::kCmdSetMessageInterval, 30, 20000), mav::kResultAccepted);
  EXPECT_EQ(s.command(mav::kCmdSetMessageInterval, 74, 20000), mav::kResultDenied);  // no VFR_HUD stream
  EXPECT_EQ(s.command(42, 0), mav::kResultUnsupported);
}

TEST(StandIn, GateAndPilotInputFailsafe) {
  Sub s;
  s.command(mav::kCmdComponentArmDisarm, 1);
  s.run(1.0, sticks(0, 1000), 254);  // another GCS: dropped, so no pilot input at all
  EXPECT_EQ(s.v.manual_accepted(), 0u);
  EXPECT_GT(s.v.manual_dropped(), 0u);
  EXPECT_NEAR(s.v.body().nu.r_rad_s, 0.0, 1e-9);
  mav::ManualControl wrong_target = sticks(0, 0);
  wrong_target.target = 2;
  s.run(0.5, wrong_target);
  EXPECT_EQ(s.v.manual_accepted(), 0u);
  s.run(1.4, sticks(0, 0), 0);  // 2.9 s since arming without valid pilot input
  EXPECT_TRUE(s.v.armed());
  s.run(0.2, sticks(0, 0), 0);
  EXPECT_FALSE(s.v.armed());
  EXPECT_EQ(s.v.pilot_failsafes(), 1u);
  bool said = false;
  for (const auto& o : s.out)
    if (const auto* t = std::get_if<mav::Statustext>(&o))
      said = said || std::string(t->text.data()).find("pilot") != std::string::npos;
  EXPECT_TRUE(said);
}

TEST(StandIn, SticksAreThrustAndYawRate) {
  Sub s;
  s.command(mav::kCmdComponentArmDisarm, 1);
  s.run(3.0, sticks(0, 600));
  // r 600 at gain 0.5 -> 45 deg/s clockwise -> -0.785 rad/s counter-clockwise.
  EXPECT_NEAR(s.v.body().nu.r_rad_s, -45.0 * M_PI / 180.0, 0.01);
  Sub f;
  f.command(mav::kCmdComponentArmDisarm, 1);
  f.run(20.0, sticks(1000, 0));
  // Thrust fraction 0.5 of 113.14 N against 4.03 u + 18.18 u^2.
  const double force = 0.5 * 113.14;
  const double u = (-4.03 + std::sqrt(4.03 * 4.03 + 4 * 18.18 * force)) / (2 * 18.18);
  EXPECT_NEAR(f.v.body().nu.u_m_s, u, 0.01 * u);
}

TEST(StandIn, BackendFeedForwardThroughTheStandInGivesTheCommandedVelocity) {
  for (const double want : {0.1, 0.2, 0.3, -0.2}) {
    Sub s;
    s.command(mav::kCmdComponentArmDisarm, 1);
    mav::StickInput in;
    in.v_xi_m_s = want;
    s.run(15.0, mav::sticks_for(in, mav::FeedForwardParams{}, mav::ArduSubInputParams{}, 1));
    // One stick step is 0.2 us -> 1/400 x 0.5 of 113 N; at 0.2 m/s that is ~3 % of speed.
    EXPECT_NEAR(s.v.body().nu.u_m_s, want, 0.04 * std::abs(want) + 0.004) << want;
  }
}

TEST(StandIn, ClimbDemandInAltHoldOnly) {
  Sub s;
  s.command(mav::kCmdComponentArmDisarm, 1);
  s.run(1.0, sticks(0, 0, 800));  // MANUAL: depth held
  EXPECT_NEAR(s.v.depth_m(), 0.8, 1e-9);
  s.command(mav::kCmdDoSetMode, 1, 2);
  s.run(1.0, sticks(0, 0, 800));
  EXPECT_NEAR(s.v.depth_m(), 0.8 - 0.3, 0.01);  // (800 - 500) / 500 x 0.5 m/s for 1 s
}

TEST(StandIn, ResetPutsTheHullAtRestAtThePoseAndKeepsArmingAndMode) {
  Sub s;
  s.command(mav::kCmdComponentArmDisarm, 1);
  s.command(mav::kCmdDoSetMode, 1, 2);  // ALT_HOLD
  s.run(3.0, sticks(1000, 400, 800));
  ASSERT_GT(s.v.body().nu.u_m_s, 0.1);
  ASSERT_GT(std::abs(s.v.depth_m() - 0.8), 0.1);
  s.v.reset({1.5, -0.25, 0.7});
  EXPECT_DOUBLE_EQ(s.v.body().pose.x, 1.5);
  EXPECT_DOUBLE_EQ(s.v.body().pose.y, -0.25);
  EXPECT_DOUBLE_EQ(s.v.body().pose.theta, 0.7);
  EXPECT_EQ(s.v.body().nu.u_m_s, 0.0);
  EXPECT_EQ(s.v.body().nu.r_rad_s, 0.0);
  EXPECT_DOUBLE_EQ(s.v.depth_m(), 0.8);
  for (double f : s.v.thrusts()) EXPECT_EQ(f, 0.0);
  EXPECT_TRUE(s.v.armed());
  EXPECT_EQ(s.v.mode(), 2u);
  s.run(0.5, sticks(0, 0));  // neutral sticks: it stays about where it was put
  EXPECT_NEAR(s.v.body().pose.x, 1.5, 0.01);
}
