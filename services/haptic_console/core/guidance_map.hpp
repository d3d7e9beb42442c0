// Whether the console uses a control/guidance sample, judged by the stick map h the sample
// says control computed phi_d = h^-1(u) with (common/stickmap/stick_map_check.hpp). A pull
// toward a phi_d from a different h would steer the operator to the wrong yaw rate, so such
// guidance is refused (no haptic pull; the HUD shows assistance off with the reason); a
// control from before the check sends no h: its guidance is accepted unchecked (a warning).
// Pure: no DDS, no clock (times are passed in); thread-compatible.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "common/stickmap/stick_map.hpp"

namespace cohelm::haptic_console {

enum class MapMatch : std::uint8_t {
  kSame,     ///< control's h is the console's: accept
  kUnknown,  ///< the sample carries no h (an older control): accept unchecked
  kDiffers,  ///< refuse
};

struct MapVerdict {
  MapMatch match{MapMatch::kSame};
  /// kDiffers: "stick map differs from control's: <key> control X console Y"; else empty.
  std::string reason;
  bool accept() const { return match != MapMatch::kDiffers; }
  bool operator==(const MapVerdict&) const = default;
};

/// control: the h carried by the sample, nullopt when it carries none.
MapVerdict judge_stick_map(const std::optional<stickmap::StickShape>& control,
                           const stickmap::StickShape& console);

/// The log lines of a stream of verdicts, rate-limited: a line when the verdict (match and
/// reason) differs from the last one logged, at most one line per quiet_s; a verdict that
/// stays after a suppressed change is logged once the quiet time has passed. So a steady
/// mismatch is logged once, and maps that flap cannot flood the log.
class MapVerdictLog {
 public:
  enum class Level : std::uint8_t { kInfo, kWarn, kError };
  struct Line {
    Level level{Level::kInfo};
    std::string text;
  };

  /// quiet_s: minimum time between two lines, >= 0, s (console.fault_log_quiet_s).
  explicit MapVerdictLog(double quiet_s) : quiet_s_(quiet_s) {}

  /// The line to log for verdict v seen at monotonic now_s, nullopt when none is due.
  std::optional<Line> note(const MapVerdict& v, double now_s);

 private:
  double quiet_s_;
  std::optional<MapVerdict> logged_;  // the verdict of the last line
  double logged_s_{0.0};              // and when it was logged
};

}  // namespace cohelm::haptic_console
