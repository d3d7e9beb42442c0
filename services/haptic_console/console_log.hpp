// The console node's log lines that are not part of its control flow: what changed in the
// loop's output, the SDL device's events, the statistics at shutdown. DDS thread only.
#pragma once

#include <spdlog/spdlog.h>

#include "services/haptic_console/console_node.hpp"
#include "services/haptic_console/devices/sdl_device.hpp"
#include "services/haptic_console/display.hpp"

namespace cohelm::haptic_console {

/// State changes between two outputs (mode request, device, input arming, guidance,
/// assist-off, the pilot's arm requests, refusals, markers, speed gain); last.cycle == 0: the first.
void log_output_changes(spdlog::logger& log, const LoopOutbox& o, const LoopOutbox& last);

/// Drains the SDL device's events into the log; the no-force-feedback warning once per process.
void log_device_events(spdlog::logger& log, SdlDevice& sdl, const SdlParams& p, bool& no_ff_warned);

/// The loop's, the SDL device's (if any) and the display's (if any) statistics.
void log_loop_summary(spdlog::logger& log, const LoopTiming& timing, const SdlDevice* sdl, const SdlParams& p,
                      const DisplayWindow* display);

}  // namespace cohelm::haptic_console
