// The haptic_console node: the joystick on the bus.
//
// Threads (none of them waits for another):
//   loop thread     the 1 kHz haptic loop (ConsoleLoop::run): absolute-deadline sleeps on
//                   CLOCK_MONOTONIC, one Device::step per cycle; reads the latest inputs from
//                   a Latest<LoopInbox> and writes its outputs to a Latest<LoopOutbox>. No
//                   DDS, no logging, no allocation, no lock (the simulated operator's own
//                   core does allocate a little: README.md).
//   DDS thread      run(): a WaitSet over every reader and the stop condition. Takes samples
//                   as they arrive (guidance is stamped with its receipt time on the
//                   monotonic clock there), validates them, fills the inbox; publishes
//                   operator/input at console.publish_rate_hz from the newest outbox (only
//                   while the loop makes progress), publishes TARGET_SEEN events, builds the
//                   simulated participant on TRIAL_START / mission/path, logs state changes.
//   display thread  with --display: DisplayWindow at <= 30 Hz, fed by the DDS thread.
//   SDL thread      with --device sdl and sdl.io_thread: the SDL calls (sdl_device.hpp).
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/runtime/runtime.hpp"
#include "mission.h"
#include "services/haptic_console/core/trial_setup.hpp"
#include "services/haptic_console/devices/device.hpp"
#include "services/haptic_console/devices/mailbox.hpp"
#include "services/haptic_console/haptic_console_config.hpp"
#include "services/haptic_console/loop_thread.hpp"

namespace cohelm::haptic_console {

/// control/status as the loop uses it.
struct StatusSample {
  double received_s{0.0};  ///< monotonic receipt time, s
  ControlMode mode{ControlMode::kManual};
  bool active{false};
  AssistReason reason{AssistReason::kManualMode};
};

/// vehicle/state's arming as the loop uses it (what the arm chord asks depends on it).
struct VehicleArmSample {
  double received_s{0.0};  ///< monotonic receipt time, s
  bool armed{false};
};

/// DDS thread -> loop: the newest value of every input.
struct LoopInbox {
  std::optional<GuidanceSample> guidance;
  std::optional<StatusSample> status;
  std::optional<TruthSample> truth;
  std::optional<VehicleArmSample> vehicle;
  std::uint32_t trial_seq{0};  ///< counts TRIAL_START events; a change applies trial_mode
  ModeRequest trial_mode{ModeRequest::kNone};
};

/// Loop -> DDS thread: the newest cycle's result and the loop's timing.
struct LoopOutbox {
  std::uint64_t cycle{0};  ///< cycles run, 1 (0: none yet)
  double t_s{0.0};         ///< monotonic time of the cycle, s
  DeviceOutputs dev;
  ModeRequest mode_request{ModeRequest::kNone};
  double window_period_max_ms{0.0};  ///< longest period in the last full second, ms
  double window_work_max_ms{0.0};    ///< longest cycle work in the last full second, ms
  std::uint64_t overruns{0};         ///< cycles whose work exceeded the period, since start
};

/// The loop's histograms (common/runtime/loop_timing.hpp).
using LoopTiming = runtime::LoopTiming;

/// The loop body around a Device: mode request (default, trial, mode button), the
/// assistance state for the simulated operator, dt clamping, timing.
class ConsoleLoop {
 public:
  ConsoleLoop(Device& dev, const LoopParams& p);

  /// One cycle at monotonic time t_s, dt_s after the previous one (clamped to
  /// [0, dt_max_s]). Never blocks or allocates (beyond what the device does).
  LoopOutbox cycle(double t_s, double dt_s, const LoopInbox& in);

  /// The real-time loop on the calling thread until `stop`: a runtime::DeadlineLoop (absolute
  /// deadlines, re-phased after an overrun) that reads `in`, runs cycle(), writes `out` and
  /// records timing. Starts and stops the device.
  void run(const std::atomic<bool>& stop, Latest<LoopInbox>& in, Latest<LoopOutbox>& out);

  /// Valid after run() returned (or between cycles on the loop thread).
  const LoopTiming& timing() const { return timing_; }
  /// Any thread: the device has started and the loop runs.
  bool started() const { return started_.load(std::memory_order_acquire); }
  /// What the loop thread's preparation (loop_thread.hpp) got; valid once started().
  const LoopThreadOptions& thread_options() const { return thread_opts_; }
  const LoopThreadResult& thread_result() const { return thread_res_; }
  /// The loop thread's CPU time over the run, share of one CPU, and the part of it spent
  /// spinning (loop.spin_us); valid after run() returned.
  double cpu_share() const { return cpu_share_; }
  double spin_share() const { return spin_share_; }

 private:
  Device& dev_;
  LoopParams p_;
  LoopTiming timing_;
  runtime::DeadlineLoop clock_;
  ModeRequest mode_;
  std::uint32_t trial_seen_{0};
  std::uint32_t toggles_seen_{0};
  std::uint64_t cycles_{0};
  std::atomic<bool> started_{false};
  LoopThreadOptions thread_opts_;
  LoopThreadResult thread_res_;
  double cpu_share_{0.0};
  double spin_share_{0.0};
};

/// Runs the node until ctx is stopping; returns the exit status.
int run(runtime::Context& ctx, const Config& cfg);

// --- pieces of the node, exposed for tests (the pure ones are in core/trial_setup.hpp) ---

/// The operator's world of a mission/path sample (operator_world() of core/trial_setup.hpp on
/// its values); nullopt (and why) when the path is empty, not finite or malformed.
std::optional<OperatorWorld> operator_world(const cohelm_mission_PathMap& m, std::string* why);

}  // namespace cohelm::haptic_console
