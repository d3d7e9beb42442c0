// The control node: the DDS shell around ControlCore (core/control_core.hpp).
//
// Event-driven with a periodic floor. The node blocks on one waitset (the read conditions
// of vision/path and operator/input, and the stop condition). Whenever it wakes it takes
// what arrived on vision/path, operator/input, vehicle/state and mission/path and checks
// each sample (a non-finite or out-of-range one is dropped, counted, and logged once per
// burst of that fault kind), keeping the latest accepted sample of each topic. A newly
// accepted path observation or operator input triggers a step at once: ControlCore::step()
// and control/command, control/guidance and control/status are published. Steps are at
// least 1/control.max_rate_hz apart (an input arriving sooner is stepped on at that
// moment, coalesced with whatever else arrived), and at most 1/control.rate_hz apart: the
// periodic floor keeps the dead man, the staleness checks and the hand-over blend running
// when no input comes. max_rate_hz = rate_hz gives the former purely periodic loop.
//
// Staleness is judged by receive time on CLOCK_MONOTONIC, never by the sender's stamp. A
// sample taken at a wake-up arrived after the previous drain, so it is stamped with that
// earlier drain time: its age is overestimated by at most one period and never
// underestimated, so a sample that waited out a stalled node is not fed as fresh.
//
// The command and the guidance carry frame_stamp_ns / frame_seq of the observation the
// step used (0 when none), so each hop can be timed from the camera's capture.
//
// Single-threaded: run() owns every reader, writer and the core on the calling thread.
#pragma once

#include "common/runtime/runtime.hpp"
#include "services/control/control_config.hpp"

namespace cohelm::control {

/// Runs the node until ctx is stopping; returns the exit status (0). Throws
/// config::ConfigError (exit 2) for a rejected Config and dds errors during set-up.
int run(runtime::Context& ctx, const Config& cfg);

}  // namespace cohelm::control
