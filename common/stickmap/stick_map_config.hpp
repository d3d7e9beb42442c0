// The stick map h's parameters as configuration: one key set (stick_map.*), described once,
// that control and haptic_console both bind (each in its own deploy/config file), so the
// two services' files cannot name or range them differently. The trial service refuses
// to run a study whose two files hold different values.
#pragma once

#include "common/stickmap/stick_map.hpp"

namespace cohelm::config {
class Binder;
}

namespace cohelm::stickmap {

/// Binds s to stick_map.omega_max_rad_s (0, 3] rad/s, stick_map.phi_max_rad (0, 1] rad,
/// stick_map.phi_deadband_rad [0, 0.5] rad (below phi_max / 2: the services' cores check
/// it) and stick_map.rounding [0.01, 0.5] 1.
void describe(config::Binder& b, StickShape& s);

}  // namespace cohelm::stickmap
