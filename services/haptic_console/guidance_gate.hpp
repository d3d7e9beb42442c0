// The console's gate for control/guidance samples by the stick map h they carry
// (core/guidance_map.hpp): converts the message, judges it against the console's own
// stick_map.* and logs the verdict's changes, rate-limited. Used on the DDS thread only.
#pragma once

#include <spdlog/spdlog.h>

#include <string>

#include "control.h"
#include "services/haptic_console/core/guidance_map.hpp"

namespace cohelm::haptic_console {

/// The h a sample carries; nullopt when stick_map_set is false (an older control).
std::optional<stickmap::StickShape> stick_map_of(const cohelm_control_HapticGuidance& m);

class GuidanceGate {
 public:
  /// own: the console's stick map; log_quiet_s: at most one verdict line per this, s.
  GuidanceGate(const stickmap::StickShape& own, double log_quiet_s) : own_(own), log_(log_quiet_s) {}

  /// True when the sample may be used; false: refuse it (refused() says why).
  bool admit(const cohelm_control_HapticGuidance& m, double now_s, spdlog::logger& log);
  /// Why the newest sample was refused (the HUD's text); empty after an accepted one.
  const std::string& refused() const { return refused_; }

 private:
  stickmap::StickShape own_;
  MapVerdictLog log_;
  std::string refused_;
};

}  // namespace cohelm::haptic_console
