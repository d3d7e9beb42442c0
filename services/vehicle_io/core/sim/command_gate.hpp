// The onboard failsafe between the command topic and the velocity controller (DESIGN.md
// section 4). The node hands every received command to submit() with its receive time
// and calls update() once per control step with the current time; what update() returns
// is the only setpoint that reaches the controller.
//
// - A command with a non-finite or out-of-range component, or received before the last
//   accepted one, is dropped and counted; it never reaches the controller.
// - With no fresh valid command (age > timeout_s), before the first one, while the
//   command writer is lost or while disarmed, the setpoint is zero and the failsafe flag
//   and reason are set.
// - When fresh commands return after a failsafe, the setpoint is ramped in: it is the
//   command scaled by a factor rising linearly from 0 to 1 over ramp_time_s, so the
//   vehicle does not lurch. Any new failsafe restarts the ramp from 0.
//
// Times are seconds on one monotonic clock chosen by the caller (a double holds
// CLOCK_REALTIME in seconds to better than 1 us). Pure and deterministic; a value type,
// thread-compatible (the node serialises the calls).
#pragma once

#include <cstdint>

#include "services/vehicle_io/core/sim/types.hpp"

namespace cohelm::vehicle_io::sim {

/// Mirrors cohelm::vehicle::FailsafeReason of idl/vehicle.idl, same order and values
/// (the node converts with a static_cast; the core must not include DDS headers).
enum class FailsafeReason : std::uint8_t {
  kNone = 0,            ///< commands are fresh
  kNoCommand = 1,       ///< no command received yet since start
  kCommandTimeout = 2,  ///< no fresh valid command within the timeout
  kWriterLost = 3,      ///< the command writer lost liveliness or unmatched
  kDisarmed = 4,        ///< the vehicle is disarmed
};

/// A short stable name ("none", "no_command", ...), for logs.
const char* to_string(FailsafeReason reason);

struct CommandGateParams {
  double timeout_s{0.25};   ///< command age beyond which the failsafe fires, default 0.25, (0, 10], s
  double ramp_time_s{1.0};  ///< time to ramp back to the full command after a failsafe, default 1, [0, 10], s
  double max_abs_u_m_s{1.5};    ///< largest accepted |v_xi|, default 1.5 (BlueROV2 top speed), (0, 3], m/s
  double max_abs_v_m_s{1.0};    ///< largest accepted |v_eta|, default 1, (0, 3], m/s
  double max_abs_r_rad_s{1.5};  ///< largest accepted |omega|, default 1.5, (0, 5], rad/s
  bool armed_at_start{true};    ///< initial arming state, default true (the sim has no arming switch)
};

/// Why submit() accepted or dropped a command.
enum class CommandVerdict : std::uint8_t {
  kAccepted,
  kNonFinite,   ///< a component or the receive time is NaN or infinite
  kOutOfRange,  ///< a component exceeds its max_abs_*
  kStale,       ///< received before the last accepted command (out of order)
};

/// What the controller applies at this step.
struct GateOutput {
  BodyVelocity setpoint{};                            ///< the setpoint to apply; zero in failsafe
  bool failsafe{true};                                ///< the setpoint is held at zero by the failsafe
  FailsafeReason reason{FailsafeReason::kNoCommand};  ///< why, kNone when not in failsafe
  double ramp{0.0};                                   ///< resume factor applied to the command, [0, 1]
};

class CommandGate {
 public:
  explicit CommandGate(const CommandGateParams& params = {});

  /// Validates a command received at receive_time_s; an accepted one becomes the latest.
  CommandVerdict submit(const BodyVelocity& command, double receive_time_s);

  /// Inputs the node owns: arming and the liveliness of the command writer.
  void set_armed(bool armed) { armed_ = armed; }
  void set_writer_alive(bool alive) { writer_alive_ = alive; }
  bool armed() const { return armed_; }

  /// The setpoint at time now_s (not earlier than the previous call). A non-finite now_s
  /// counts as a timeout.
  GateOutput update(double now_s);

  std::uint32_t commands_applied() const { return applied_; }  ///< accepted commands since start
  std::uint32_t commands_dropped() const { return dropped_; }  ///< rejected commands since start
  const CommandGateParams& params() const { return params_; }

 private:
  CommandVerdict validate(const BodyVelocity& c, double t) const;

  CommandGateParams params_;
  BodyVelocity command_{};
  double command_time_s_{0.0};
  bool have_command_{false};
  bool armed_{true};
  bool writer_alive_{true};
  bool in_failsafe_{true};
  double resume_start_s_{0.0};
  std::uint32_t applied_{0};
  std::uint32_t dropped_{0};
};

}  // namespace cohelm::vehicle_io::sim
