// The pilot's head-up display, as data: what the HUD over the video shows, built from the
// latest samples of the bus and the clock (passed in), without drawing anything. The display
// (display.cpp) draws a HudView; tests check HudView without a window.
//
// Levels: kOk (green), kInfo (white), kWarn (amber), kAlarm (red). The banner is the single
// most urgent condition (build_hud's order below); nothing urgent: no banner.
//
// Heading: the world frame is the map (x right, y up, yaw CCW from +x, frames.hpp); the HUD
// shows it as a compass heading with the map's +y as north, clockwise:
// heading_deg = wrap360(90 - yaw_deg).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "services/haptic_console/core/sim_operator.hpp"

namespace cohelm::haptic_console {

enum class HudLevel : std::uint8_t { kOk, kInfo, kWarn, kAlarm };

/// Mirrors vehicle.idl's FailsafeReason (same order).
enum class FailsafeReason : std::uint8_t { kNone, kNoCommand, kCommandTimeout, kWriterLost, kDisarmed };

struct HudParams {
  /// A topic whose newest sample is older than this is stale; default 0.5, range [0.05, 10], s
  /// (display.stale_s).
  double stale_s{0.5};
  /// Battery below this is a warning; default 14.8, range [0, 60], V (a 4S pack's nominal voltage).
  double battery_warn_v{14.8};
  /// Battery below this is an alarm (and a banner); default 14.0, range [0, battery_warn_v], V.
  double battery_alarm_v{14.0};
  /// Video slower than this is a warning; default 10, range [0, 60], Hz.
  double video_min_hz{10.0};
  /// Video latency above this is a warning; default 0.3, range [0.01, 10], s.
  double video_latency_warn_s{0.3};
  /// Valid path observations slower than this: the line says the rate is degraded and why;
  /// default 8, range [0, 60], Hz (control's assistance wants about 10 a second).
  double path_min_hz{8.0};
};

/// The rule between fields: battery_alarm_v <= battery_warn_v; throws config::KeyError
/// ("hud.battery_alarm_v", a std::invalid_argument) otherwise. Each field's own range (above)
/// is checked where the config binds it (haptic_console_config.cpp), not again here.
void validate(const HudParams& p);

/// vehicle/state as the HUD uses it.
struct HudVehicle {
  double received_s{0.0};  ///< monotonic receipt time, s
  double depth_m{0.0};
  double yaw_rad{0.0};
  bool armed{false};
  bool failsafe{false};
  FailsafeReason failsafe_reason{FailsafeReason::kNone};
  double battery_v{0.0};
  bool link_ok{true};
  double link_age_s{0.0};
  bool telemetry_stale{false};
  std::uint32_t vehicle_mode{0};  ///< ArduSub custom_mode
};

/// control/status as the HUD uses it.
struct HudStatus {
  double received_s{0.0};
  ControlMode mode{ControlMode::kManual};
  bool active{false};
  AssistReason reason{AssistReason::kManualMode};
  double blend{0.0};
};

/// Video arrival statistics (VideoMeter::stats).
struct HudVideo {
  bool any{false};         ///< a frame was received
  double last_s{0.0};      ///< receipt time of the newest frame, monotonic, s
  double rate_hz{0.0};     ///< frames received in the last window / window
  double latency_s{0.0};   ///< mean (receipt - capture stamp) over the window, s
  bool latency_ok{false};  ///< false: no frame in the window had a usable stamp
};

/// The topics whose link health is listed (age of the newest sample).
enum class HudTopic : std::uint8_t { kVehicle, kCamera, kPath, kStatus, kGuidance, kCount };
inline constexpr std::array<std::string_view, static_cast<std::size_t>(HudTopic::kCount)> kHudTopicNames{
    "vehicle/state", "camera/image", "vision/path", "control/status", "control/guidance"};

/// Whether a recording is running, as far as the console can tell (console_node: a live
/// recorder participant on the bus). kUnknown: not looked for.
enum class HudRecording : std::uint8_t { kUnknown, kOn, kOff };

struct HudInputs {
  double t_s{0.0};  ///< now, monotonic, s
  std::optional<HudVehicle> vehicle;
  std::optional<HudStatus> status;
  HudVideo video;
  /// Valid vision/path observations (a VideoMeter fed one sample per valid observation).
  HudVideo path_valid;
  /// Why vision's newest invalid observation was invalid (its status), empty when none was.
  std::string path_reject;
  /// Receipt time of each topic's newest sample (monotonic, s); nullopt: none yet.
  std::array<std::optional<double>, static_cast<std::size_t>(HudTopic::kCount)> received{};
  HudRecording recording{HudRecording::kUnknown};
  // The console itself (the loop's newest outputs).
  double phi_y_rad{0.0};
  double phi_d_rad{0.0};  ///< guidance target as rendered (filtered), rad
  double guidance_weight{0.0};
  bool guidance_fresh{false};
  double phi_max_rad{0.35};
  bool device_ok{true};
  bool input_armed{true};  ///< the console's input is live (SDL: after its arm button)
  bool assist_off_held{false};
  /// Why the console refuses control's guidance (core/guidance_map.hpp: "stick map differs
  /// from control's: ..."); empty when it uses it. Shown as assistance off with the reason.
  std::string guidance_refused;
  double speed_gain{1.0};    ///< the gamepad's speed gain step, (0, 1]
  std::uint32_t markers{0};  ///< marker presses so far
};

struct HudItem {
  std::string text;
  HudLevel level{HudLevel::kInfo};
};

/// The guidance as a target on the yaw scale (stick left = scale left, as the stick moves).
struct HudYawScale {
  double stick_pos{0.0};     ///< phi_y / phi_max, clamped to [-1, 1] (> 0 left)
  bool target_shown{false};  ///< fresh guidance with weight > 0
  double target_pos{0.0};    ///< phi_d / phi_max, clamped to [-1, 1]
  bool on_target{false};     ///< |target - stick| within 10 % of the travel
  double weight{0.0};        ///< 0..1: how strongly the guidance acts
};

struct HudView {
  bool banner{false};
  HudItem banner_item;            ///< the most urgent condition
  std::vector<HudItem> warnings;  ///< every urgent condition, the banner's first
  HudItem depth;
  bool heading_valid{false};
  double heading_deg{0.0};  ///< compass heading, [0, 360)
  HudItem heading;
  HudItem battery;
  HudItem armed;
  HudItem flight_mode;  ///< the autopilot's mode and cohelm's control mode
  HudItem assistance;
  HudItem video;
  HudItem path;  ///< the valid path observation rate; degraded: why (video or vision)
  HudItem recording;
  std::vector<HudItem> links;  ///< one per HudTopic, in order
  HudYawScale yaw;
};

HudView build_hud(const HudInputs& in, const HudParams& p);

/// Compass heading of a world yaw (see the header), [0, 360).
double compass_heading_deg(double yaw_rad);

/// ArduSub's name of a custom_mode number ("STABILIZE", "ALT_HOLD", "MANUAL", ...), "MODE n"
/// for one it does not know.
std::string ardusub_mode_name(std::uint32_t mode);

/// Short words for the states (the HUD's wording, also used by the node's log).
std::string_view failsafe_text(FailsafeReason r);
std::string_view assist_reason_text(AssistReason r);

/// Receipt rate and latency of the video over a sliding window; fixed capacity, no
/// allocation after construction.
class VideoMeter {
 public:
  /// window_s: default 1, range (0, 10], s.
  explicit VideoMeter(double window_s = 1.0);
  /// A frame received at monotonic t_s, latency_s after its capture stamp (non-finite or
  /// negative beyond -0.05 s, e.g. clocks apart: not counted for the latency).
  void add(double t_s, double latency_s);
  HudVideo stats(double now_s) const;

 private:
  static constexpr std::size_t kCap = 256;
  double window_s_;
  std::array<double, kCap> t_{};
  std::array<double, kCap> lat_{};
  std::size_t head_{0};
  std::size_t n_{0};
};

}  // namespace cohelm::haptic_console
