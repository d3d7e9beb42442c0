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

#include "common/config/config.hpp"
#include "common/dds/qos.hpp"
#include "common/dds/topics.hpp"
#include "common/runtime/runtime.hpp"
#include "mission.h"
#include "services/haptic_console/core/console.hpp"
#include "services/haptic_console/core/sim_operator.hpp"
#include "services/haptic_console/devices/device.hpp"
#include "services/haptic_console/devices/mailbox.hpp"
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
  /// control/status older than this counts as "no assistance" for the simulated operator;
  /// default 0.5, range [0.05, 10], s (control publishes at 50 Hz).
  double status_timeout_s{0.5};
  /// Mode requested until a trial or the mode button changes it; default kMc.
  ModeRequest default_mode{ModeRequest::kMc};
};

/// control/status as the loop uses it.
struct StatusSample {
  double received_s{0.0};  ///< monotonic receipt time, s
  ControlMode mode{ControlMode::kManual};
  bool active{false};
  AssistReason reason{AssistReason::kManualMode};
};

/// DDS thread -> loop: the newest value of every input.
struct LoopInbox {
  std::optional<GuidanceSample> guidance;
  std::optional<StatusSample> status;
  std::optional<TruthSample> truth;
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

/// Histograms of the loop's period, wake-up lateness and work time (1 us bins up to 20 ms,
/// preallocated), for the p50 / p99 / max at shutdown. add() never allocates.
class LoopTiming {
 public:
  explicit LoopTiming(double nominal_period_s);
  void add(double period_s, double late_s, double work_s);

  struct Summary {
    std::uint64_t cycles{0};
    double nominal_ms{0.0};
    double period_p50_ms{0.0}, period_p99_ms{0.0}, period_max_ms{0.0}, period_min_ms{0.0};
    double late_p50_ms{0.0}, late_p99_ms{0.0}, late_max_ms{0.0};
    double work_p50_ms{0.0}, work_p99_ms{0.0}, work_max_ms{0.0};
    std::uint64_t overruns{0};      ///< work longer than the period
    std::uint64_t long_periods{0};  ///< periods longer than 1.5 nominal
  };
  Summary summary() const;

 private:
  struct Hist {
    std::vector<std::uint32_t> bins;
    std::uint64_t n{0};
    double max_s{0.0};
    double min_s{1e9};
    void add(double s);
    double quantile_ms(double q) const;
  };
  double nominal_s_;
  Hist period_, late_, work_;
  std::uint64_t overruns_{0};
  std::uint64_t long_{0};
};

/// The loop body around a Device: mode request (default, trial, mode button), the
/// assistance state for the simulated operator, dt clamping, timing.
class ConsoleLoop {
 public:
  ConsoleLoop(Device& dev, const LoopParams& p);

  /// One cycle at monotonic time t_s, dt_s after the previous one (clamped to
  /// [0, dt_max_s]). Never blocks or allocates (beyond what the device does).
  LoopOutbox cycle(double t_s, double dt_s, const LoopInbox& in);

  /// The real-time loop on the calling thread until `stop`: sleeps to absolute deadlines,
  /// reads `in`, runs cycle(), writes `out`, records timing. Starts and stops the device.
  void run(const std::atomic<bool>& stop, Latest<LoopInbox>& in, Latest<LoopOutbox>& out);

  /// Valid after run() returned (or between cycles on the loop thread).
  const LoopTiming& timing() const { return timing_; }
  /// Any thread: the device has started and the loop runs.
  bool started() const { return started_.load(std::memory_order_acquire); }

 private:
  Device& dev_;
  LoopParams p_;
  LoopTiming timing_;
  ModeRequest mode_;
  std::uint32_t trial_seen_{0};
  std::uint32_t toggles_seen_{0};
  std::uint64_t cycles_{0};
  std::uint64_t overruns_{0};
  double win_period_max_ms_{0.0}, win_work_max_ms_{0.0};
  double last_period_max_ms_{0.0}, last_work_max_ms_{0.0};
  std::uint64_t win_cycles_{0};
  std::atomic<bool> started_{false};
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
  /// stick.*, haptic.*, speed.*, yaw.* (stick.phi_max_rad is yaw.phi_max_rad).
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
  DisplayParams disp{};
  dds::QosConfig qos{};
  dds::topics::Names topics{};
};

void describe(config::Binder& b, Config& c);

/// Builds the devices' parameter structs from a loaded Config and checks what the binder
/// cannot (cross-key rules; the cores' constructors). Throws config::ConfigError naming the key.
void validate(const Config& c);

/// Runs the node until ctx is stopping; returns the exit status.
int run(runtime::Context& ctx, const Config& cfg);

// --- pieces of the node, exposed for tests ---

/// The seeds of a TRIAL_START's detail "population_seed=S trial_seed=T" (other words are
/// ignored); nullopt when either is missing or not an unsigned integer.
struct TrialSeeds {
  std::uint64_t population_seed{0};
  std::uint64_t trial_seed{0};
};
std::optional<TrialSeeds> parse_trial_detail(std::string_view detail);

/// The simulated participant's noise seed for a trial seed: the same SplitMix64 mix as the
/// trial service's lockstep runner, mix_seed(T, 11) (services/trial/core), so a live trial
/// gives its participant the noise a lockstep run of the same trial gives.
std::uint64_t operator_noise_seed(std::uint64_t trial_seed);

/// Participant `participant` (1-based) of the population `population_seed`, from `base`,
/// with the trial's noise seed: draw_participant({}, S, participant - 1, base).
OperatorParams trial_participant(const OperatorParams& base, std::uint64_t population_seed, int participant,
                                 std::uint64_t trial_seed);

/// The operator's world of a mission/path sample; nullopt (and why) when the path is empty
/// or malformed.
std::optional<OperatorWorld> operator_world(const cohelm_mission_PathMap& m, std::string* why);

}  // namespace cohelm::haptic_console
