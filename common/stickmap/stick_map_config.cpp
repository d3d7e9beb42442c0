#include "common/stickmap/stick_map_config.hpp"

#include "common/config/config.hpp"
#include "common/stickmap/stick_map_check.hpp"

namespace cohelm::stickmap {

void describe(config::Binder& b, StickShape& s) {
  b.positive(std::string(kKeyOmegaMax), s.omega_max_rad_s, 3.0, "rad/s",
             "yaw rate at full stick travel, h's saturation (control: also the limit of |omega| and |u|)");
  b.positive(std::string(kKeyPhiMax), s.phi_max_rad, 1.0, "rad",
             "full lateral stick travel, where h reaches omega_max (the simulated stick's stops)");
  b.num(std::string(kKeyDeadband), s.phi_deadband_rad, 0.0, 0.5, "rad",
        "|phi_y| below this gives h = 0; below phi_max_rad / 2");
  b.num(std::string(kKeyRounding), s.rounding, 0.01, 0.5, "1",
        "fraction of the live travel rounded quadratically at each end of h");
}

}  // namespace cohelm::stickmap
