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

#include <string>

#include "common/config/config.hpp"
#include "common/dds/qos.hpp"
#include "common/dds/topics.hpp"
#include "common/runtime/runtime.hpp"
#include "services/control/core/control_params.hpp"

namespace cohelm::control {

struct Config {
  /// Floor rate of the control step (a step at least this often, even without input).
  /// Default 50, range [5, 500], Hz; the period must be at most half of
  /// timeouts.operator_timeout_s.
  double rate_hz{50.0};
  /// Ceiling of the step and publication rate of all three outputs, however fast inputs
  /// arrive. Default 1000, range [5, 2000], Hz; at least rate_hz (equal: purely periodic).
  double max_rate_hz{1000.0};
  /// Mode after start: "mc" or "cc". Default "mc". Overrides law.initial_mode.
  std::string default_mode{"mc"};
  /// VelocityCommand.depth_m sent with every command; < 0 sends -1 (hold the current depth).
  /// Default -1, range [-1, 300], m (positive down).
  double depth_setpoint_m{-1.0};
  /// A fault kind (topic, fault, field) is logged again only after this long without it;
  /// every dropped sample is still counted. Default 1, range [0.05, 600], s.
  double fault_log_quiet_s{1.0};
  /// Every field of the core (keys law.*, limits.*, stick.*, guidance.*, timeouts.*,
  /// blend.*, inputs.*, each named after its field); initial_mode comes from default_mode.
  ControlParams law;
  dds::QosConfig qos;
  dds::topics::Names topics;
};

/// Binds every key of Config. Ranges that depend on other keys (e.g. phi_deadband_rad <=
/// phi_max_rad / 2) are checked by core_params().
void describe(config::Binder& b, Config& c);

/// The core's parameters of a loaded Config, with initial_mode from default_mode. Throws
/// config::ConfigError naming the key when validate_params() rejects them or when the
/// cycle is too slow for the operator timeout.
ControlParams core_params(const Config& c);

/// Runs the node until ctx is stopping; returns the exit status (0). Throws
/// config::ConfigError (exit 2) for a rejected Config and dds errors during set-up.
int run(runtime::Context& ctx, const Config& cfg);

}  // namespace cohelm::control
