// The HUD model (core/hud.hpp): what is shown, at which level, for each state of the bus.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "common/config/key_error.hpp"
#include "services/haptic_console/core/hud.hpp"
#include "tests/unit/haptic_console/hud_fixture.hpp"

using namespace cohelm::haptic_console;

namespace {

HudInputs normal() { return healthy_hud(); }

bool has_warning(const HudView& v, const std::string& start) {
  for (const auto& w : v.warnings)
    if (w.text.rfind(start, 0) == 0) return true;
  return false;
}

}  // namespace

TEST(Hud, NormalStateHasNoBannerAndReadsEveryField) {
  const HudView v = build_hud(normal(), HudParams{});
  EXPECT_FALSE(v.banner) << v.banner_item.text;
  EXPECT_TRUE(v.warnings.empty());
  EXPECT_EQ(v.depth.text, "DEPTH 1.25 m");
  EXPECT_TRUE(v.heading_valid);
  EXPECT_NEAR(v.heading_deg, 90.0, 1e-9);
  EXPECT_EQ(v.heading.text, "HDG 090");
  EXPECT_EQ(v.battery.text, "BAT 15.9 V");
  EXPECT_EQ(v.battery.level, HudLevel::kOk);
  EXPECT_EQ(v.armed.text, "ARMED");
  EXPECT_EQ(v.flight_mode.text, "CC  MANUAL");
  EXPECT_EQ(v.assistance.text, "ASSIST ON");
  EXPECT_EQ(v.assistance.level, HudLevel::kOk);
  EXPECT_EQ(v.video.text, "VIDEO 30.0 Hz  80 ms");
  EXPECT_EQ(v.video.level, HudLevel::kOk);
  EXPECT_EQ(v.recording.text, "REC");
  ASSERT_EQ(v.links.size(), kHudTopicNames.size());
  EXPECT_EQ(v.links[0].text, "vehicle/state  0.02 s");
  for (const auto& l : v.links) EXPECT_EQ(l.level, HudLevel::kOk) << l.text;
  EXPECT_TRUE(v.yaw.target_shown);
  EXPECT_DOUBLE_EQ(v.yaw.target_pos, -0.5);
  EXPECT_DOUBLE_EQ(v.yaw.stick_pos, 0.0);
  EXPECT_FALSE(v.yaw.on_target);
}

TEST(Hud, TheGamepadsSpeedGainAndMarkersAreShownOnceTheyMatter) {
  HudInputs in = normal();
  in.speed_gain = 0.6;
  in.markers = 2;
  const HudView v = build_hud(in, HudParams{});
  EXPECT_EQ(v.flight_mode.text, "CC  MANUAL  GAIN 60 %");
  EXPECT_EQ(v.recording.text, "REC  MARK 2");
  EXPECT_FALSE(v.banner) << "neither is a warning";
}

TEST(Hud, APathObservationRateBelowTheMinimumSaysWhy) {
  HudInputs in = normal();
  HudView v = build_hud(in, HudParams{});
  EXPECT_EQ(v.path.text, "PATH 25.0 Hz");
  EXPECT_EQ(v.path.level, HudLevel::kOk);
  // the link delivers too few frames (the tether's video budget at its floor)
  in.video.rate_hz = 6.0;
  in.path_valid.rate_hz = 5.0;
  v = build_hud(in, HudParams{});
  EXPECT_EQ(v.path.text, "PATH 5.0 Hz: video slow (link/camera)");
  EXPECT_EQ(v.path.level, HudLevel::kWarn);
  // frames arrive, vision rejects them
  in.video.rate_hz = 30.0;
  in.path_valid.rate_hz = 2.0;
  in.path_reject = "LOW_CONFIDENCE";
  v = build_hud(in, HudParams{});
  EXPECT_EQ(v.path.text, "PATH 2.0 Hz: vision: LOW_CONFIDENCE");
  EXPECT_EQ(v.path.level, HudLevel::kWarn);
  // frames arrive, every one is valid, but too few: vision cannot keep up
  in.path_reject.clear();
  v = build_hud(in, HudParams{});
  EXPECT_EQ(v.path.text, "PATH 2.0 Hz: vision slow");
  // no valid observation at all, no video
  in.path_valid = {};
  in.video = {};
  v = build_hud(in, HudParams{});
  EXPECT_EQ(v.path.text, "PATH 0.0 Hz: video slow (link/camera)");
  // the threshold is the parameter
  HudParams p;
  p.path_min_hz = 0.0;
  EXPECT_EQ(build_hud(in, p).path.level, HudLevel::kOk);
}

TEST(Hud, CompassHeadingIsClockwiseFromMapUp) {
  EXPECT_NEAR(compass_heading_deg(M_PI / 2), 0.0, 1e-9);  // map +y: north
  EXPECT_NEAR(compass_heading_deg(M_PI), 270.0, 1e-9);    // map -x: west
  EXPECT_NEAR(compass_heading_deg(-M_PI / 2), 180.0, 1e-9);
  EXPECT_NEAR(compass_heading_deg(0.1), 90.0 - 0.1 * 180.0 / M_PI, 1e-9);
  EXPECT_NEAR(compass_heading_deg(2 * M_PI + M_PI / 2), 0.0, 1e-9);
  const double h = compass_heading_deg(M_PI / 2 + 1e-12);
  EXPECT_TRUE(h >= 0.0 && h < 360.0) << h;
  EXPECT_EQ(compass_heading_deg(NAN), 0.0);
}

TEST(Hud, FailsafeIsAnAlarmBannerWithItsReason) {
  HudInputs in = normal();
  in.vehicle->failsafe = true;
  in.vehicle->failsafe_reason = FailsafeReason::kCommandTimeout;
  const HudView v = build_hud(in, HudParams{});
  ASSERT_TRUE(v.banner);
  EXPECT_EQ(v.banner_item.text, "FAILSAFE: command timeout");
  EXPECT_EQ(v.banner_item.level, HudLevel::kAlarm);
}

TEST(Hud, DisarmedIsAWarningNotAFailsafeAlarm) {
  HudInputs in = normal();
  in.vehicle->armed = false;
  in.vehicle->failsafe = true;
  in.vehicle->failsafe_reason = FailsafeReason::kDisarmed;
  const HudView v = build_hud(in, HudParams{});
  ASSERT_TRUE(v.banner);
  EXPECT_EQ(v.banner_item.text, "DISARMED");
  EXPECT_EQ(v.banner_item.level, HudLevel::kWarn);
  EXPECT_EQ(v.armed.text, "DISARMED");
  EXPECT_FALSE(has_warning(v, "FAILSAFE"));
}

TEST(Hud, TheMostUrgentConditionWinsTheBanner) {
  HudInputs in = normal();
  in.vehicle->armed = false;
  in.video.last_s = 98.0;  // stale video: a warning
  in.vehicle->failsafe = true;
  in.vehicle->failsafe_reason = FailsafeReason::kWriterLost;
  HudView v = build_hud(in, HudParams{});
  EXPECT_EQ(v.banner_item.text, "FAILSAFE: control lost (writer gone)");
  EXPECT_TRUE(has_warning(v, "VIDEO STALE 2.0 s"));
  EXPECT_TRUE(has_warning(v, "DISARMED"));
  in.vehicle->link_ok = false;
  in.vehicle->link_age_s = 3.14;
  v = build_hud(in, HudParams{});
  EXPECT_EQ(v.banner_item.text, "VEHICLE LINK LOST: heartbeat 3.1 s ago");
  in.vehicle->received_s = 90.0;
  v = build_hud(in, HudParams{});
  EXPECT_EQ(v.banner_item.text, "VEHICLE STATE STALE 10.0 s");
  in.vehicle.reset();
  v = build_hud(in, HudParams{});
  EXPECT_EQ(v.banner_item.text, "NO VEHICLE STATE");
  EXPECT_EQ(v.depth.text, "DEPTH --");
  EXPECT_FALSE(v.heading_valid);
}

TEST(Hud, StaleVideoIsAWarningBannerAndTheVideoItemSaysSo) {
  HudInputs in = normal();
  in.video.last_s = 97.5;
  const HudView v = build_hud(in, HudParams{});
  EXPECT_EQ(v.banner_item.text, "VIDEO STALE 2.5 s");
  EXPECT_EQ(v.banner_item.level, HudLevel::kWarn);
  EXPECT_EQ(v.video.text, "VIDEO stale 2.5 s");
  in.video = {};
  EXPECT_EQ(build_hud(in, HudParams{}).banner_item.text, "NO VIDEO");
}

TEST(Hud, SlowOrLateVideoIsAWarning) {
  HudInputs in = normal();
  in.video.rate_hz = 5.0;
  EXPECT_EQ(build_hud(in, HudParams{}).video.level, HudLevel::kWarn);
  in = normal();
  in.video.latency_s = 0.5;
  EXPECT_EQ(build_hud(in, HudParams{}).video.level, HudLevel::kWarn);
  in.video.latency_ok = false;
  EXPECT_EQ(build_hud(in, HudParams{}).video.text, "VIDEO 30.0 Hz  latency ?");
}

TEST(Hud, AssistanceStatesAndReasons) {
  HudInputs in = normal();
  in.status->blend = 0.4;
  EXPECT_EQ(build_hud(in, HudParams{}).assistance.text, "ASSIST BLENDING 40 %");
  in.status->active = false;
  in.status->reason = AssistReason::kPathInvalid;
  HudView v = build_hud(in, HudParams{});
  EXPECT_EQ(v.assistance.text, "ASSIST OFF: no valid path");
  EXPECT_EQ(v.assistance.level, HudLevel::kWarn);
  in.status->reason = AssistReason::kOperatorOff;
  in.assist_off_held = true;
  EXPECT_EQ(build_hud(in, HudParams{}).assistance.text,
            "ASSIST OFF: held off by the pilot [off button held]");
  in.assist_off_held = false;
  in.status->reason = AssistReason::kManualMode;
  in.status->mode = ControlMode::kManual;
  v = build_hud(in, HudParams{});
  EXPECT_EQ(v.assistance.level, HudLevel::kInfo);
  EXPECT_EQ(v.flight_mode.text, "MC  MANUAL");
  in.status->reason = AssistReason::kDeadman;
  EXPECT_EQ(build_hud(in, HudParams{}).assistance.level, HudLevel::kAlarm);
  in.status->received_s = 99.0;
  v = build_hud(in, HudParams{});
  EXPECT_EQ(v.assistance.text, "ASSIST: status stale 1.0 s");
  EXPECT_EQ(v.banner_item.text, "CONTROL STATUS STALE");
  EXPECT_EQ(v.flight_mode.text, "--  MANUAL");
}

TEST(Hud, BatteryLevels) {
  HudInputs in = normal();
  in.vehicle->battery_v = 14.5;
  HudView v = build_hud(in, HudParams{});
  EXPECT_EQ(v.battery.level, HudLevel::kWarn);
  EXPECT_FALSE(v.banner);
  in.vehicle->battery_v = 13.2;
  v = build_hud(in, HudParams{});
  EXPECT_EQ(v.battery.level, HudLevel::kAlarm);
  EXPECT_EQ(v.banner_item.text, "BATTERY LOW 13.2 V");
}

TEST(Hud, LinkAgesAndMissingTopics) {
  HudInputs in = normal();
  in.received[static_cast<std::size_t>(HudTopic::kPath)] = 97.0;
  in.received[static_cast<std::size_t>(HudTopic::kGuidance)].reset();
  const HudView v = build_hud(in, HudParams{});
  EXPECT_EQ(v.links[2].text, "vision/path  3.00 s");
  EXPECT_EQ(v.links[2].level, HudLevel::kWarn);
  EXPECT_EQ(v.links[4].text, "control/guidance  none");
  EXPECT_EQ(v.links[4].level, HudLevel::kWarn);
}

TEST(Hud, YawScaleMarker) {
  HudInputs in = normal();
  in.phi_d_rad = 1.0;  // beyond the travel: pinned at the end
  in.phi_y_rad = 0.34;
  HudView v = build_hud(in, HudParams{});
  EXPECT_DOUBLE_EQ(v.yaw.target_pos, 1.0);
  EXPECT_TRUE(v.yaw.on_target);
  in.guidance_fresh = false;
  v = build_hud(in, HudParams{});
  EXPECT_FALSE(v.yaw.target_shown);
  in.guidance_fresh = true;
  in.guidance_weight = 0.0;
  EXPECT_FALSE(build_hud(in, HudParams{}).yaw.target_shown);
  in.guidance_weight = NAN;
  EXPECT_FALSE(build_hud(in, HudParams{}).yaw.target_shown);
  in.guidance_weight = 1.0;
  in.phi_d_rad = NAN;
  EXPECT_FALSE(build_hud(in, HudParams{}).yaw.target_shown);
}

TEST(Hud, StickNotArmedAndJoystickMissing) {
  HudInputs in = normal();
  in.input_armed = false;
  HudView v = build_hud(in, HudParams{});
  EXPECT_EQ(v.banner_item.text, "STICK NOT ARMED: centre it and press arm");
  EXPECT_EQ(v.armed.text, "ARMED  stick off");
  in.device_ok = false;
  v = build_hud(in, HudParams{});
  EXPECT_EQ(v.banner_item.text, "JOYSTICK MISSING: zero input");
  EXPECT_EQ(v.banner_item.level, HudLevel::kAlarm);
}

TEST(Hud, ArduSubModeNames) {
  EXPECT_EQ(ardusub_mode_name(2), "ALT_HOLD");
  EXPECT_EQ(ardusub_mode_name(19), "MANUAL");
  EXPECT_EQ(ardusub_mode_name(77), "MODE 77");
}

TEST(Hud, ValidateChecksTheRuleBetweenFieldsWithItsKey) {
  EXPECT_NO_THROW(validate(HudParams{}));
  HudParams p;
  p.battery_alarm_v = 15.0;  // above battery_warn_v 14.8
  try {
    validate(p);
    ADD_FAILURE() << "battery_alarm_v above battery_warn_v accepted";
  } catch (const cohelm::config::KeyError& e) {
    EXPECT_EQ(e.key(), "hud.battery_alarm_v");
    EXPECT_EQ(e.rule(), "must be at most hud.battery_warn_v");
  }
  p.battery_alarm_v = p.battery_warn_v;  // equal is allowed
  EXPECT_NO_THROW(validate(p));
  p.battery_alarm_v = NAN;  // NaN is not "at most": but the key's own range (the Binder) refuses it first
  EXPECT_NO_THROW(validate(p));
  // A single field's range is the config Binder's (haptic_console_config.cpp), not repeated here.
  p = HudParams{};
  p.stale_s = 100.0;
  p.video_min_hz = 1000.0;
  EXPECT_NO_THROW(validate(p));
}

TEST(Hud, RefusedGuidanceShowsAssistanceOffWithTheReason) {
  HudInputs in = normal();
  ASSERT_EQ(build_hud(in, HudParams{}).assistance.text, "ASSIST ON");
  in.guidance_refused = "stick map differs from control's: stick_map.rounding control 0.3 console 0.2";
  const HudView v = build_hud(in, HudParams{});
  EXPECT_EQ(v.assistance.text,
            "ASSIST OFF: stick map differs from control's: stick_map.rounding control 0.3 console 0.2");
  EXPECT_EQ(v.assistance.level, HudLevel::kWarn);
  EXPECT_TRUE(has_warning(v, "GUIDANCE REFUSED: stick map differs from control's: stick_map.rounding"));
  EXPECT_TRUE(v.banner);
  in.guidance_refused.clear();
  EXPECT_EQ(build_hud(in, HudParams{}).assistance.text, "ASSIST ON");
}

TEST(VideoMeter, RateAndLatencyOverTheWindow) {
  VideoMeter m(1.0);
  EXPECT_FALSE(m.stats(0.0).any);
  for (int i = 0; i < 90; ++i) m.add(10.0 + i / 30.0, i % 2 == 0 ? 0.05 : 0.07);
  const HudVideo s = m.stats(10.0 + 89 / 30.0);
  EXPECT_TRUE(s.any);
  EXPECT_NEAR(s.rate_hz, 31.0, 1.01);  // 30 or 31 frames lie in a closed 1 s window
  EXPECT_NEAR(s.latency_s, 0.06, 0.002);
  EXPECT_TRUE(s.latency_ok);
  EXPECT_NEAR(s.last_s, 10.0 + 89 / 30.0, 1e-12);
  // No frames for 5 s: rate 0, still "any" with the last time.
  const HudVideo later = m.stats(20.0);
  EXPECT_EQ(later.rate_hz, 0.0);
  EXPECT_FALSE(later.latency_ok);
  // Unusable stamps do not enter the latency; the capacity wraps without harm.
  VideoMeter w(1.0);
  for (int i = 0; i < 1000; ++i) w.add(i * 0.001, NAN);
  const HudVideo ws = w.stats(0.999);
  EXPECT_NEAR(ws.rate_hz, 256.0, 1e-9);
  EXPECT_FALSE(ws.latency_ok);
  EXPECT_THROW(VideoMeter(0.0), std::invalid_argument);
}
