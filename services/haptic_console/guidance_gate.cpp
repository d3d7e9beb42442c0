#include "services/haptic_console/guidance_gate.hpp"

namespace cohelm::haptic_console {

std::optional<stickmap::StickShape> stick_map_of(const cohelm_control_HapticGuidance& m) {
  if (!m.stick_map_set) return std::nullopt;
  return stickmap::StickShape{m.stick_omega_max_rad_s, m.stick_phi_max_rad, m.stick_phi_deadband_rad,
                              m.stick_rounding};
}

bool GuidanceGate::admit(const cohelm_control_HapticGuidance& m, double now_s, spdlog::logger& log) {
  const MapVerdict v = judge_stick_map(stick_map_of(m), own_);
  refused_ = v.reason;
  if (const auto line = log_.note(v, now_s)) {
    switch (line->level) {
      case MapVerdictLog::Level::kError:
        log.error("{}", line->text);
        break;
      case MapVerdictLog::Level::kWarn:
        log.warn("{}", line->text);
        break;
      case MapVerdictLog::Level::kInfo:
        log.info("{}", line->text);
        break;
    }
  }
  return v.accept();
}

}  // namespace cohelm::haptic_console
