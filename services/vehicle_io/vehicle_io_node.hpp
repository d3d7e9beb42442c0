// The vehicle_io node: the vehicle on the bus. It loads the scenario and latches it on
// mission/path, feeds control/command through the onboard failsafe (CommandGate,
// DESIGN.md section 4) to a Backend, and publishes vehicle/state, camera/image and, when
// the backend knows it, sim/truth. trial/event TRIAL_START puts the vehicle back at the
// scenario's start. See README.md for the timing and every config key.
//
// Threads: the control thread (run()) steps the backend at rates.step_hz and publishes
// state and truth; a camera thread grabs and publishes frames at rates.camera_hz, so a
// slow frame never delays the 100 Hz truth.
#pragma once

#include <optional>
#include <string>

#include "common/runtime/runtime.hpp"
#include "services/vehicle_io/vehicle_io_config.hpp"

namespace cohelm::vehicle_io {

/// Command-line options beyond the common ones.
struct Options {
  std::string backend{"sim"};         ///< --backend sim|mavlink
  std::optional<double> rate_factor;  ///< --rate-factor F, overrides sim.rate_factor
};

/// Runs the node until ctx stops. Throws config::ConfigError (exit 2) for an unavailable
/// backend, a scenario that does not load, or keys that contradict each other.
int run(runtime::Context& ctx, const Config& cfg, const Options& opt);

}  // namespace cohelm::vehicle_io
