// The control node: the DDS shell around ControlCore (core/control_core.hpp).
//
// Every cycle (control.rate_hz, 50 Hz by default, on a RateLoop) it takes what arrived on
// vision/path, operator/input, vehicle/state and mission/path, checks each sample (a
// non-finite or out-of-range one is dropped, counted, and logged once per burst of that
// fault kind), keeps the latest accepted sample of each topic, calls ControlCore::step()
// and publishes control/command, control/guidance and control/status.
//
// Staleness is judged by receive time on CLOCK_MONOTONIC, never by the sender's stamp. A
// sample taken in a cycle arrived after the previous cycle's drain, so it is stamped with
// that earlier drain time: its age is overestimated by at most one period and never
// underestimated, so a sample that waited out a stalled cycle is not fed as fresh.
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
  /// Control cycle and publication rate of all three outputs. Default 50, range [5, 500], Hz;
  /// the period must be at most half of timeouts.operator_timeout_s.
  double rate_hz{50.0};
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
