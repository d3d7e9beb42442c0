// The control service's configuration: Config, every key of it with default, range and
// unit (describe(), declared here once), and its mapping to the core's ControlParams.
// No DDS: linked by the control node and by the trial service's lockstep runner, so a
// study runs with exactly the parameters the live service uses.
#pragma once

#include <string>

#include "common/config/config.hpp"
#include "common/dds/qos_config.hpp"
#include "common/dds/topics.hpp"
#include "common/stickmap/stick_map.hpp"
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
  /// h (keys stick_map.*, common/stickmap): law's omega_max_rad_s, phi_max_rad,
  /// phi_deadband_rad and stick_rounding come from here.
  stickmap::StickShape stick_map;
  dds::QosConfig qos;
  dds::topics::Names topics;
};

/// Binds every key of Config. Ranges that depend on other keys (e.g. phi_deadband_rad <=
/// phi_max_rad / 2) are checked by core_params().
void describe(config::Binder& b, Config& c);

/// The core's parameters of a loaded Config, with initial_mode from default_mode. Throws
/// config::ConfigError naming the key when check_params() rejects them or when the
/// cycle is too slow for the operator timeout.
ControlParams core_params(const Config& c);

}  // namespace cohelm::control
