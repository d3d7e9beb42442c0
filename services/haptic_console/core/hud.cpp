#include "services/haptic_console/core/hud.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <fmt/format.h>
#include <stdexcept>

#include "services/haptic_console/core/param_check.hpp"

namespace cohelm::haptic_console {

namespace {

double age(const HudInputs& in, double received_s) { return in.t_s - received_s; }

}  // namespace

void validate(const HudParams& p) {
  // Each field's own range is the config's (haptic_console_config.cpp, display.* and hud.*
  // keys); only the rule between two fields is checked here.
  require_key(!(p.battery_alarm_v > p.battery_warn_v), "hud", "battery_alarm_v",
              "must be at most hud.battery_warn_v");
}

double compass_heading_deg(double yaw_rad) {
  if (!std::isfinite(yaw_rad)) return 0.0;
  double h = std::fmod(90.0 - yaw_rad * 180.0 / 3.14159265358979323846, 360.0);
  if (h < 0.0) h += 360.0;
  if (h >= 360.0) h -= 360.0;
  return h;
}

std::string ardusub_mode_name(std::uint32_t mode) {
  switch (mode) {
    case 0:
      return "STABILIZE";
    case 1:
      return "ACRO";
    case 2:
      return "ALT_HOLD";
    case 3:
      return "AUTO";
    case 4:
      return "GUIDED";
    case 7:
      return "CIRCLE";
    case 9:
      return "SURFACE";
    case 16:
      return "POSHOLD";
    case 19:
      return "MANUAL";
    case 20:
      return "MOTOR_DETECT";
    default:
      return "MODE " + std::to_string(mode);
  }
}

std::string_view failsafe_text(FailsafeReason r) {
  switch (r) {
    case FailsafeReason::kNone:
      return "failsafe";
    case FailsafeReason::kNoCommand:
      return "no command received yet";
    case FailsafeReason::kCommandTimeout:
      return "command timeout";
    case FailsafeReason::kWriterLost:
      return "control lost (writer gone)";
    case FailsafeReason::kDisarmed:
      return "disarmed";
  }
  return "?";
}

std::string_view assist_reason_text(AssistReason r) {
  switch (r) {
    case AssistReason::kActive:
      return "active";
    case AssistReason::kManualMode:
      return "manual mode";
    case AssistReason::kPathInvalid:
      return "no valid path";
    case AssistReason::kPathStale:
      return "path stale";
    case AssistReason::kOperatorOff:
      return "held off by the pilot";
    case AssistReason::kDeadman:
      return "dead man: input stale, zero command";
    case AssistReason::kNoVehicle:
      return "no vehicle state";
  }
  return "?";
}

HudView build_hud(const HudInputs& in, const HudParams& p) {
  HudView v;
  auto warn = [&](std::string text, HudLevel level) { v.warnings.push_back({std::move(text), level}); };

  // ---- vehicle/state
  const HudVehicle* veh = in.vehicle ? &*in.vehicle : nullptr;
  const bool veh_fresh = veh != nullptr && age(in, veh->received_s) <= p.stale_s;
  if (veh == nullptr) {
    warn("NO VEHICLE STATE", HudLevel::kAlarm);
  } else if (!veh_fresh) {
    warn(fmt::format("VEHICLE STATE STALE {:.1f} s", age(in, veh->received_s)), HudLevel::kAlarm);
  }
  if (veh != nullptr) {
    if (!veh->link_ok)
      warn(fmt::format("VEHICLE LINK LOST: heartbeat {:.1f} s ago", veh->link_age_s), HudLevel::kAlarm);
    if (veh->failsafe && veh->failsafe_reason != FailsafeReason::kDisarmed)
      warn("FAILSAFE: " + std::string(failsafe_text(veh->failsafe_reason)), HudLevel::kAlarm);
  }
  if (!in.device_ok) warn("JOYSTICK MISSING: zero input", HudLevel::kAlarm);
  if (veh != nullptr && veh->battery_v < p.battery_alarm_v)
    warn(fmt::format("BATTERY LOW {:.1f} V", veh->battery_v), HudLevel::kAlarm);
  if (veh != nullptr && veh->telemetry_stale) warn("TELEMETRY STALE", HudLevel::kWarn);
  const bool video_fresh = in.video.any && age(in, in.video.last_s) <= p.stale_s;
  if (!in.video.any) {
    warn("NO VIDEO", HudLevel::kWarn);
  } else if (!video_fresh) {
    warn(fmt::format("VIDEO STALE {:.1f} s", age(in, in.video.last_s)), HudLevel::kWarn);
  }
  if (veh != nullptr && !veh->armed) warn("DISARMED", HudLevel::kWarn);
  if (in.device_ok && !in.input_armed) warn("STICK NOT ARMED: centre it and press arm", HudLevel::kWarn);
  const HudStatus* st = in.status ? &*in.status : nullptr;
  const bool st_fresh = st != nullptr && age(in, st->received_s) <= p.stale_s;
  if (!st_fresh) warn(st == nullptr ? "NO CONTROL STATUS" : "CONTROL STATUS STALE", HudLevel::kWarn);
  if (!in.guidance_refused.empty()) warn("GUIDANCE REFUSED: " + in.guidance_refused, HudLevel::kWarn);
  if (!v.warnings.empty()) {
    v.banner = true;
    v.banner_item = v.warnings.front();
  }

  if (veh != nullptr) {
    const HudLevel l = veh_fresh && !veh->telemetry_stale ? HudLevel::kInfo : HudLevel::kWarn;
    v.depth = {fmt::format("DEPTH {:.2f} m", veh->depth_m), l};
    v.heading_valid = true;
    v.heading_deg = compass_heading_deg(veh->yaw_rad);
    v.heading = {fmt::format("HDG {:03.0f}", std::fmod(std::round(v.heading_deg), 360.0)), l};
    const HudLevel bl = veh->battery_v < p.battery_alarm_v  ? HudLevel::kAlarm
                        : veh->battery_v < p.battery_warn_v ? HudLevel::kWarn
                                                            : HudLevel::kOk;
    v.battery = {fmt::format("BAT {:.1f} V", veh->battery_v), bl};
    v.armed = veh->armed ? HudItem{"ARMED", HudLevel::kOk} : HudItem{"DISARMED", HudLevel::kWarn};
  } else {
    v.depth = {"DEPTH --", HudLevel::kAlarm};
    v.heading = {"HDG --", HudLevel::kAlarm};
    v.battery = {"BAT --", HudLevel::kAlarm};
    v.armed = {"ARMED ?", HudLevel::kAlarm};
  }
  if (!in.input_armed) {
    v.armed.text += "  stick off";
    v.armed.level = std::max(v.armed.level, HudLevel::kWarn);
  }

  std::string mode = st_fresh ? (st->mode == ControlMode::kCooperative ? "CC" : "MC") : "--";
  if (veh != nullptr) mode += "  " + ardusub_mode_name(veh->vehicle_mode);
  // The gamepad's speed gain, only when it limits the speed (full speed needs no reminder).
  if (in.speed_gain < 0.995) mode += fmt::format("  GAIN {:.0f} %", 100.0 * in.speed_gain);
  v.flight_mode = {mode, st_fresh ? HudLevel::kInfo : HudLevel::kWarn};

  // ---- assistance (refused guidance: whatever control says, the stick is not guided)
  if (!in.guidance_refused.empty()) {
    v.assistance = {"ASSIST OFF: " + in.guidance_refused, HudLevel::kWarn};
  } else if (st == nullptr) {
    v.assistance = {"ASSIST: no control status", HudLevel::kAlarm};
  } else if (!st_fresh) {
    v.assistance = {fmt::format("ASSIST: status stale {:.1f} s", age(in, st->received_s)), HudLevel::kAlarm};
  } else if (st->active && st->blend < 0.995) {
    v.assistance = {fmt::format("ASSIST BLENDING {:.0f} %", 100.0 * std::clamp(st->blend, 0.0, 1.0)),
                    HudLevel::kInfo};
  } else if (st->active) {
    v.assistance = {"ASSIST ON", HudLevel::kOk};
  } else {
    const HudLevel l = st->reason == AssistReason::kManualMode ? HudLevel::kInfo
                       : st->reason == AssistReason::kDeadman  ? HudLevel::kAlarm
                                                               : HudLevel::kWarn;
    v.assistance = {"ASSIST OFF: " + std::string(assist_reason_text(st->reason)), l};
  }
  if (in.assist_off_held) v.assistance.text += " [off button held]";

  // ---- video
  if (!in.video.any) {
    v.video = {"VIDEO none", HudLevel::kWarn};
  } else if (!video_fresh) {
    v.video = {fmt::format("VIDEO stale {:.1f} s", age(in, in.video.last_s)), HudLevel::kWarn};
  } else {
    std::string t = fmt::format("VIDEO {:.1f} Hz", in.video.rate_hz);
    t += in.video.latency_ok ? fmt::format("  {:.0f} ms", in.video.latency_s * 1e3) : "  latency ?";
    const bool slow = in.video.rate_hz < p.video_min_hz;
    const bool late = in.video.latency_ok && in.video.latency_s > p.video_latency_warn_s;
    v.video = {t, slow || late ? HudLevel::kWarn : HudLevel::kOk};
  }
  // ---- the valid path observation rate: degraded, and why (the video does not arrive fast
  // enough: the link or the camera; or vision rejects the frames it gets)
  {
    const double hz = in.path_valid.any ? in.path_valid.rate_hz : 0.0;
    if (hz >= p.path_min_hz) {
      v.path = {fmt::format("PATH {:.1f} Hz", hz), HudLevel::kOk};
    } else {
      std::string why;
      if (!video_fresh || in.video.rate_hz < p.video_min_hz)
        why = "video slow (link/camera)";
      else if (!in.path_reject.empty())
        why = "vision: " + in.path_reject;
      else
        why = "vision slow";
      v.path = {fmt::format("PATH {:.1f} Hz: {}", hz, why), HudLevel::kWarn};
    }
  }

  switch (in.recording) {
    case HudRecording::kOn:
      v.recording = {"REC", HudLevel::kOk};
      break;
    case HudRecording::kOff:
      v.recording = {"NOT RECORDING", HudLevel::kWarn};
      break;
    case HudRecording::kUnknown:
      v.recording = {"REC ?", HudLevel::kInfo};
      break;
  }
  if (in.markers > 0) v.recording.text += fmt::format("  MARK {}", in.markers);  // the pilot's markers

  // ---- link health
  for (std::size_t i = 0; i < in.received.size(); ++i) {
    const std::string name(kHudTopicNames[i]);
    if (!in.received[i]) {
      v.links.push_back({name + "  none", HudLevel::kWarn});
    } else {
      const double a = std::max(0.0, age(in, *in.received[i]));
      v.links.push_back({name + (a < 10.0 ? fmt::format("  {:.2f} s", a) : fmt::format("  {:.0f} s", a)),
                         a <= p.stale_s ? HudLevel::kOk : HudLevel::kWarn});
    }
  }

  // ---- the yaw scale
  const double pm = in.phi_max_rad > 0.0 ? in.phi_max_rad : 1.0;
  auto pos = [&](double phi) { return std::isfinite(phi) ? std::clamp(phi / pm, -1.0, 1.0) : 0.0; };
  v.yaw.stick_pos = pos(in.phi_y_rad);
  v.yaw.weight = std::clamp(std::isfinite(in.guidance_weight) ? in.guidance_weight : 0.0, 0.0, 1.0);
  v.yaw.target_shown = in.guidance_fresh && v.yaw.weight > 0.0 && std::isfinite(in.phi_d_rad);
  v.yaw.target_pos = v.yaw.target_shown ? pos(in.phi_d_rad) : 0.0;
  v.yaw.on_target = v.yaw.target_shown && std::abs(v.yaw.target_pos - v.yaw.stick_pos) <= 0.1;
  return v;
}

VideoMeter::VideoMeter(double window_s) : window_s_(window_s) {
  if (!(window_s > 0.0 && window_s <= 10.0)) throw std::invalid_argument("video meter: window_s in (0, 10]");
}

void VideoMeter::add(double t_s, double latency_s) {
  if (!std::isfinite(t_s)) return;
  t_[head_] = t_s;
  lat_[head_] = std::isfinite(latency_s) && latency_s > -0.05 ? std::max(0.0, latency_s) : -1.0;
  head_ = (head_ + 1) % kCap;
  n_ = std::min(n_ + 1, kCap);
}

HudVideo VideoMeter::stats(double now_s) const {
  HudVideo s;
  if (n_ == 0) return s;
  s.any = true;
  s.last_s = t_[(head_ + kCap - 1) % kCap];
  std::size_t in_window = 0;
  std::size_t lat_n = 0;
  double lat_sum = 0.0;
  for (std::size_t k = 0; k < n_; ++k) {
    const std::size_t i = (head_ + kCap - 1 - k) % kCap;
    if (now_s - t_[i] > window_s_) break;
    if (t_[i] > now_s) continue;
    ++in_window;
    if (lat_[i] >= 0.0) {
      lat_sum += lat_[i];
      ++lat_n;
    }
  }
  s.rate_hz = static_cast<double>(in_window) / window_s_;
  s.latency_ok = lat_n > 0;
  s.latency_s = lat_n > 0 ? lat_sum / static_cast<double>(lat_n) : 0.0;
  return s;
}

}  // namespace cohelm::haptic_console
