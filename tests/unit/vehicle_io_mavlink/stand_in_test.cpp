// The ArduSub stand-in's vehicle side (core/ardusub_sim) without sockets: the sysid gate,
// commands and ACKs, the pilot-input failsafe, and the physics behind the sticks, also
// closed with the backend's feed-forward (sticks_for): a velocity asked through MAVLink is
// the velocity the stand-in settles at.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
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

TEST(StandIn, BackendCoriolisFeedForwardHoldsTheSwayInATurn) {
  // 0.2 m/s ahead while turning left at 0.25 rad/s (an R = 0.8 m arc, s_curve's bends):
  // the centripetal force m_u u r pushes the hull outward (to the right, v < 0) unless the
  // sway feed-forward asks for it, and the surge drops. Measured: sway -0.080 m/s and
  // surge 0.137 m/s without, +0.009 and 0.194 with, from the gyro's rate or the commanded
  // one alike (the rest is the sway stick's resolution: 1 us of pulse is 0.21 N, 0.03 m/s).
  const auto sway_after = [](const mav::FeedForwardParams& ff, bool gyro) {
    Sub s;
    s.command(mav::kCmdComponentArmDisarm, 1);
    mav::StickInput in;
    in.v_xi_m_s = 0.2;
    in.omega_rad_s = 0.25;
    for (int i = 0; i < 1500; ++i) {  // 15 s at 100 Hz, the sticks from the latest gyro rate
      in.yaw_rate_known = gyro;
      in.yaw_rate_rad_s = s.v.body().nu.r_rad_s;
      s.run(0.01, mav::sticks_for(in, ff, mav::ArduSubInputParams{}, 1));
    }
    return s.v.body().nu;
  };
  mav::FeedForwardParams off;
  off.surge_mass_kg = 0.0;
  off.sway_mass_kg = 0.0;
  const auto without = sway_after(off, true);
  const auto with = sway_after(mav::FeedForwardParams{}, true);
  const auto commanded = sway_after(mav::FeedForwardParams{}, false);  // no gyro: omega
  EXPECT_LT(without.v_m_s, -0.05);
  EXPECT_LT(without.u_m_s, 0.16);
  EXPECT_LT(std::abs(with.v_m_s), 0.15 * std::abs(without.v_m_s));
  EXPECT_NEAR(with.u_m_s, 0.2, 0.01);
  EXPECT_NEAR(with.r_rad_s, 0.25, 0.015);
  EXPECT_LT(std::abs(commanded.v_m_s), 0.15 * std::abs(without.v_m_s));
  // Turning right mirrors it: the feed-forward asks for sway to the other side.
  mav::StickInput right;
  right.v_xi_m_s = 0.2;
  right.omega_rad_s = -0.25;
  mav::StickInput left = right;
  left.omega_rad_s = 0.25;
  const mav::FeedForwardParams ff{};
  EXPECT_EQ(mav::sticks_for(right, ff, mav::ArduSubInputParams{}, 1).y,
            -mav::sticks_for(left, ff, mav::ArduSubInputParams{}, 1).y);
  EXPECT_LT(mav::sticks_for(left, ff, mav::ArduSubInputParams{}, 1).y, 0);  // MAVLink y right: push left
}

TEST(VelocityReference, FirstOrderStepExactOverAnyDtAndPassThroughAtZero) {
  mav::VelocityReference ref(0.3);
  auto o = ref.update(0.2, -0.1, 0.3);
  EXPECT_NEAR(o.u_m_s, 0.2 * (1.0 - std::exp(-1.0)), 1e-12);
  EXPECT_NEAR(o.v_m_s, -0.1 * (1.0 - std::exp(-1.0)), 1e-12);
  EXPECT_NEAR(o.a_u_m_s2, (0.2 - o.u_m_s) / 0.3, 1e-12);
  EXPECT_NEAR(o.a_v_m_s2, (-0.1 - o.v_m_s) / 0.3, 1e-12);
  mav::VelocityReference fine(0.3);
  for (int i = 0; i < 30; ++i) o = fine.update(0.2, -0.1, 0.01);
  EXPECT_NEAR(o.u_m_s, 0.2 * (1.0 - std::exp(-1.0)), 1e-12);  // the same after 30 small steps
  // Bad input holds the state; reset goes back to rest.
  const auto held = fine.update(std::nan(""), 0.0, 0.01);
  EXPECT_EQ(held.u_m_s, o.u_m_s);
  EXPECT_EQ(fine.update(0.2, -0.1, -1.0).v_m_s, o.v_m_s);
  fine.reset();
  EXPECT_EQ(fine.update(0.2, -0.1, 0.0).u_m_s, 0.0);
  mav::VelocityReference none(0.0);
  o = none.update(0.2, -0.1, 0.01);
  EXPECT_EQ(o.u_m_s, 0.2);
  EXPECT_EQ(o.a_v_m_s2, 0.0);
}

TEST(StandIn, ReferenceFeedForwardMakesTheHullFollowASwayStepInReferenceTime) {
  // A 0.1 m/s sway step at 0.2 m/s ahead, the sticks recomputed at 100 Hz as the backend
  // does. The steady-state thrust alone leaves the hull its own lag (M_v / D_v ~ 3.7 s
  // in sway); with the reference's acceleration term it follows the 0.3 s reference.
  const auto time_to_63 = [](double reference_time_s) {
    Sub s;
    s.command(mav::kCmdComponentArmDisarm, 1);
    mav::FeedForwardParams ff;
    ff.reference_time_s = reference_time_s;
    mav::VelocityReference ref(ff.reference_time_s);
    mav::StickInput in;
    for (int i = 0; i < 1500; ++i) {  // 15 s: first 10 s ahead only, then the sway step
      const double v_d = i < 1000 ? 0.0 : 0.1;
      const auto r = ref.update(0.2, v_d, 0.01);
      in.v_xi_m_s = r.u_m_s;
      in.v_eta_m_s = r.v_m_s;
      in.a_xi_m_s2 = r.a_u_m_s2;
      in.a_eta_m_s2 = r.a_v_m_s2;
      s.run(0.01, mav::sticks_for(in, ff, mav::ArduSubInputParams{}, 1));
      if (i >= 1000 && s.v.body().nu.v_m_s >= 0.063) return (i - 1000 + 1) * 0.01;
    }
    return 99.0;
  };
  const double lagged = time_to_63(0.0);
  const double followed = time_to_63(0.3);
  std::printf("sway step to 63 %%: %.2f s steady-state thrust only, %.2f s with the reference\n", lagged,
              followed);
  EXPECT_GT(lagged, 1.5);
  EXPECT_LT(followed, 0.6);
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
