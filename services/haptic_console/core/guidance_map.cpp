#include "services/haptic_console/core/guidance_map.hpp"

#include "common/stickmap/stick_map_check.hpp"

namespace cohelm::haptic_console {

MapVerdict judge_stick_map(const std::optional<stickmap::StickShape>& control,
                           const stickmap::StickShape& console) {
  if (!control) return {MapMatch::kUnknown, {}};
  if (const auto d = stickmap::first_difference(*control, console)) return {MapMatch::kDiffers, describe(*d)};
  return {MapMatch::kSame, {}};
}

std::optional<MapVerdictLog::Line> MapVerdictLog::note(const MapVerdict& v, double now_s) {
  if (logged_ && *logged_ == v) return std::nullopt;
  if (logged_ && now_s - logged_s_ < quiet_s_) return std::nullopt;
  const bool first = !logged_;
  logged_ = v;
  logged_s_ = now_s;
  switch (v.match) {
    case MapMatch::kDiffers:
      return Line{Level::kError, "control/guidance refused: " + v.reason +
                                     "; no haptic pull until both use the same stick_map.* values"};
    case MapMatch::kUnknown:
      return Line{
          Level::kWarn,
          "control/guidance carries no stick map (a control from before the check): accepted unchecked"};
    case MapMatch::kSame:
      break;
  }
  return Line{Level::kInfo, first ? "control/guidance: control's stick map is the console's"
                                  : "control/guidance: control's stick map is the console's again: accepted"};
}

}  // namespace cohelm::haptic_console
