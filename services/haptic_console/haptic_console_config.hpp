// The haptic_console service's configuration: Config, every key with default, range and
// unit (describe(), declared here once), the rules between keys (validate()) and the
// mapping to the core's parameters. No DDS, no SDL, no HighGUI (the device and display
// parameter structs are used from their headers only): linked by the node and by the
// trial service's lockstep runner.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/config/config.hpp"
#include "common/dds/qos_config.hpp"
#include "common/dds/topics.hpp"
#include "common/stickmap/stick_map.hpp"
#include "services/haptic_console/core/console.hpp"
#include "services/haptic_console/core/sim_operator.hpp"
#include "services/haptic_console/devices/sdl_device.hpp"
#include "services/haptic_console/devices/sim_device.hpp"
#include "services/haptic_console/display.hpp"

namespace cohelm::haptic_console {

struct LoopParams {
  /// Haptic loop rate; default 1000, range [100, 4000], Hz.
  double rate_hz{1000.0};
  /// Longest time step a cycle advances the device by after a late wake-up; default 0.01,
  /// range [0.001, 0.1], s.
  double dt_max_s{0.01};
  /// SCHED_FIFO priority of the loop thread; default 0 (normal scheduling), range [0, 99].
  /// Denied without CAP_SYS_NICE: the node warns and runs with normal scheduling.
  int rt_priority{0};
  /// Nice value of the loop thread under normal scheduling (loop_thread.hpp); default -10,
  /// range [-20, 19], 0 = unchanged. Below 0 needs CAP_SYS_NICE (or RLIMIT_NICE): else a
  /// warning and the process's own nice value.
  int nice{-10};
  /// mlockall(MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT) before the loop starts; default true.
  /// Denied (RLIMIT_MEMLOCK): a warning, and the loop runs unlocked.
  bool lock_memory{true};
  /// Scheduler slice the loop thread asks for under normal scheduling (sched_setattr's
  /// sched_runtime for SCHED_OTHER, Linux >= 6.12: a shorter slice preempts on wake-up);
  /// range [0, 100000], us, 0 = the kernel's default; the kernel clamps to [100, 100000].
  int slice_us{100};
  /// CPU the loop thread runs on alone (the process's other threads move to the other
  /// CPUs); range [-1, 1023], -1 = no placement.
  int cpu{-1};
  /// Hybrid sleep: wake this long before each deadline and spin to it; range [0, 500], us,
  /// 0 = a plain absolute sleep. Costs about spin_us / period of one CPU.
  int spin_us{0};
  /// control/status older than this counts as "no assistance" for the simulated operator;
  /// default 0.5, range [0.05, 10], s (control publishes at 50 Hz).
  double status_timeout_s{0.5};
  /// vehicle/state older than this: the vehicle's arming counts as unknown, and the arm
  /// chord asks to arm; default 1, range [0.1, 10], s (vehicle_io publishes at 50 Hz).
  double vehicle_state_timeout_s{1.0};
  /// Mode requested until a trial or the mode button changes it; default kMc.
  ModeRequest default_mode{ModeRequest::kMc};
};

struct Config {
  /// "sim" or "sdl" (--device overrides). Default "sim".
  std::string device{"sim"};
  /// Open the operator display window (--display overrides). Default false.
  bool display{false};
  /// Mode requested until a trial or the mode button changes it: "mc", "cc" or "none".
  std::string default_mode{"mc"};
  /// operator/input rate; default 100, range [10, 500], Hz.
  double publish_rate_hz{100.0};
  /// A rejected-input fault kind is logged once per burst of this quiet time; default 1,
  /// range [0.05, 600], s.
  double fault_log_quiet_s{1.0};
  /// Loop statistics log line every this long; default 10, range [0, 3600], s (0: only at the end).
  double stats_period_s{10.0};
  LoopParams loop{};
  /// h (keys stick_map.*, common/stickmap), the same key set control reads: console.yaw and
  /// the simulated stick's travel come from here (console_params()).
  stickmap::StickShape stick_map{};
  /// stick.*, haptic.*, speed.* (yaw and stick.phi_max_rad are filled from stick_map).
  ConsoleParams console{};
  // The simulated device.
  /// "operator" (the simulated operator's hand) or "none" (--hand overrides). Default "operator".
  std::string hand{"operator"};
  SimDeviceParams sim{};
  /// Participant used until a TRIAL_START names one; default 1, range [1, 100000].
  int participant{1};
  /// Population seed used until a TRIAL_START gives one; default 1, range [0, 2^53].
  std::int64_t population_seed{1};
  /// Trial seed (-> the operator's noise seed) used until a TRIAL_START gives one; default
  /// 1, range [0, 2^53].
  std::int64_t trial_seed{1};
  /// The simulated participant's parameters before the population draw (operator.*).
  OperatorParams op{};
  SdlParams sdl{};
  /// The gamepad's buttons (buttons.*; SDL GameController names), both devices.
  ButtonParams buttons{};
  /// sim.button_script: scripted presses of the sim device (core/pilot_actions.hpp); "" none.
  std::string button_script{};
  DisplayParams disp{};
  dds::QosConfig qos{};
  dds::topics::Names topics{};
};

void describe(config::Binder& b, Config& c);

/// Checks what the binder cannot: the rules between keys (the cores' constructors, which
/// report them as config::KeyError, and the SDL axes), without opening any device. Throws
/// config::ConfigError naming the key.
void validate(const Config& c);

/// The core's parameters of a loaded Config (the simulated stick's travel is stick_map.phi_max_rad).
ConsoleParams console_params(const Config& c);

/// sim.button_script parsed; throws config::ConfigError naming the key when malformed.
std::vector<ScriptedPress> button_script_of(const Config& c);

/// console.default_mode as a ModeRequest.
ModeRequest mode_of(const std::string& s);

}  // namespace cohelm::haptic_console
