#include "services/control/core/control_params.hpp"

#include <string>

#include "common/geometry/frames.hpp"
#include "common/stickmap/guidance_range.hpp"

namespace cohelm::control {

void check_params(const ControlParams& p) {
  struct Rule {
    const char* key;  // the config key of the field that breaks the rule
    double value;
    double lo;
    double hi;
    const char* rule;  // the bounds that depend on other keys
  };
  const Rule rules[] = {
      {"law.feedforward_fade_rad", p.feedforward_fade_rad, 0.01,
       0.5 * (0.5 * geometry::kPi - p.e3_margin_rad), "at most (pi/2 - law.e3_margin_rad) / 2"},
      {"stick_map.phi_deadband_rad", p.phi_deadband_rad, 0.0, 0.5 * p.phi_max_rad,
       "at most stick_map.phi_max_rad / 2"},
      {"guidance.guidance_bridge_rad_s", p.guidance_bridge_rad_s, 0.0, 0.1 * p.omega_max_rad_s,
       "at most stick_map.omega_max_rad_s / 10"},
      {"inputs.phi_input_max_rad", p.phi_input_max_rad, p.phi_max_rad, stickmap::kGuidancePhiMaxRad,
       "at least stick_map.phi_max_rad"},
  };
  for (const Rule& r : rules) {
    if (!(r.value >= r.lo && r.value <= r.hi)) {
      throw config::KeyError(r.key, std::to_string(r.value) + " outside [" + std::to_string(r.lo) + ", " +
                                        std::to_string(r.hi) + "]: " + r.rule);
    }
  }
}

}  // namespace cohelm::control
