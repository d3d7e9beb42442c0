// The simulated device: SimConsole (stick model + haptic controller + maps) with the hand of
// a SimOperator on it, or with no hand at all ("hand none": the stick moves under the motor
// alone, the longitudinal axis stays at a fixed position).
//
// The operator needs the world (mission/path) and its participant parameters (trial/event),
// which arrive on the DDS thread. That thread builds a complete SimParticipant (allocating)
// and offers it; the loop adopts it at the start of its next cycle, resets the stick, and
// hands the replaced participant back for deletion on the DDS thread (Handoff). Targets the
// operator judges come back through a ring of RecognitionEvent.
//
// Threading: step() on the loop thread; offer(), collect(), pop_recognition() on one other
// thread (the DDS thread); the counters on any thread.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "services/haptic_console/core/console.hpp"
#include "services/haptic_console/core/sim_operator.hpp"
#include "services/haptic_console/devices/device.hpp"
#include "services/haptic_console/devices/mailbox.hpp"

namespace cohelm::haptic_console {

struct SimDeviceParams {
  /// true: the simulated operator's hand holds the stick; false ("hand none"): no hand.
  /// Default true.
  bool operator_enabled{true};
  /// Longitudinal stick position with no hand; default 0, range [-1, 1], 1.
  double fixed_stick_x{0.0};
  /// sim/truth older than this: the operator lets go of the stick (it cannot see); default
  /// 0.2, range [0.01, 5], s (sim/truth comes at 100 Hz).
  double truth_timeout_s{0.2};
  /// Scripted button presses (core/pilot_actions.hpp), times from the first cycle; they run
  /// through the same ButtonLogic and PilotArm as a gamepad's (input always armed), so a test or
  /// demo drives the arm chord, disarm, markers, gain and assist-off without a pad. Default none.
  std::vector<ScriptedPress> button_script{};
};

/// A simulated participant ready to run: its operator (world and parameters inside) and the
/// generation number the node gave it (to attribute its events to its trial).
struct SimParticipant {
  SimOperator op;
  std::uint32_t generation{0};
};

/// A target the operator judged (SimOperator::recognitions()), for trial/event.
struct RecognitionEvent {
  std::uint32_t generation{0};  ///< of the participant that judged it
  std::uint32_t target{0};      ///< index into OperatorWorld::targets (= PathMap.targets)
  std::int32_t true_slits{0};
  std::int32_t judged_slits{0};
  bool correct{false};
  bool complete{false};  ///< false: the target left the view before the glance ended
};

class SimDevice : public Device {
 public:
  /// Throws std::invalid_argument when a console parameter is out of range.
  SimDevice(const ConsoleParams& console, const SimDeviceParams& p, const ButtonParams& buttons = {});
  ~SimDevice() override;
  SimDevice(const SimDevice&) = delete;
  SimDevice& operator=(const SimDevice&) = delete;

  DeviceOutputs step(const DeviceInputs& in) override;

  /// DDS thread: a participant to adopt at the next cycle (replaces one not yet adopted).
  void offer(std::unique_ptr<SimParticipant> p) { handoff_.offer(std::move(p)); }
  /// DDS thread: deletes participants the loop has replaced.
  void collect() { handoff_.collect(); }
  /// DDS thread: the next judged target, if any.
  bool pop_recognition(RecognitionEvent& e) { return events_.pop(e); }
  /// Any thread: judged targets lost to a full ring (the DDS thread was too slow).
  std::uint64_t recognitions_dropped() const { return events_.dropped(); }
  /// Any thread: generation of the participant in use (0: none yet).
  std::uint32_t generation() const { return generation_.load(std::memory_order_relaxed); }

  const SimConsole& console() const { return console_; }
  const SimDeviceParams& params() const { return p_; }

 private:
  SimConsole console_;
  SimDeviceParams p_;
  Handoff<SimParticipant> handoff_;
  SpscRing<RecognitionEvent, 64> events_;
  SimParticipant* current_{nullptr};  // owned; replaced through handoff_
  std::size_t reported_{0};           // recognitions of current_ already pushed
  std::atomic<std::uint32_t> generation_{0};
  PadActions actions_;
  double script_t0_s_{-1.0};  // time of the first cycle (< 0: none yet)
};

}  // namespace cohelm::haptic_console
