// The input device behind the console's 1 kHz loop: the simulated stick with its simulated
// operator (sim_device.hpp) or a real joystick through SDL2 (sdl_device.hpp).
//
// Threading: start(), step() and stop() are called on the loop thread only, start() before
// the first cycle (it may allocate and block: device set-up), stop() after the last.
// step() must not block, allocate, log or call DDS.
#pragma once

#include <cstdint>
#include <optional>

#include "common/geometry/se2.hpp"
#include "services/haptic_console/core/haptic_controller.hpp"
#include "services/haptic_console/core/pilot_actions.hpp"
#include "services/haptic_console/core/sim_operator.hpp"

namespace cohelm::haptic_console {

/// Mirrors input.idl's ModeRequest (same order).
enum class ModeRequest : std::uint8_t { kNone, kMc, kCc };

/// The vehicle as the simulator reports it (sim/truth), for the simulated operator.
struct TruthSample {
  double received_s{0.0};            ///< receipt time on the node's monotonic clock, s
  geometry::Pose2 pose;              ///< true pose, world frame
  geometry::Vec2 velocity_body_m_s;  ///< true body velocity (xi forward, eta left), m/s
  double yaw_rate_rad_s{0.0};        ///< rad/s
};

struct DeviceInputs {
  double t_s{0.0};                         ///< monotonic time at the start of the cycle, s
  double dt_s{0.0};                        ///< time since the previous cycle (clamped), s
  std::optional<GuidanceSample> guidance;  ///< latest guidance received, if any
  AssistState assist;                      ///< control's assistance (for the simulated operator)
  std::optional<TruthSample> truth;        ///< latest sim/truth, if any
  std::optional<bool> vehicle_armed;       ///< vehicle/state's armed, when fresh (the arm chord's meaning)
};

/// One cycle's result: what operator/input carries, and what the motor did.
struct DeviceOutputs {
  double stick_x{0.0};            ///< longitudinal axis, -1..1
  double speed_m_s{0.0};          ///< V = speed map of stick_x, m/s
  double phi_y_rad{0.0};          ///< lateral stick angle, > 0 left, rad
  double phi_rate_rad_s{0.0};     ///< its rate, rad/s
  double omega_d_rad_s{0.0};      ///< h(phi_y), rad/s
  double hand_force_n{0.0};       ///< the hand's force on the lateral axis (simulated; 0 when unknown), N
  bool assist_off{false};         ///< the assistance-off button is held
  bool device_ok{false};          ///< the device is present and read without error
  bool armed{true};               ///< the input is live (SDL: after the arm chord; sim: always)
  std::uint32_t mode_toggles{0};  ///< mode-toggle presses since start (buttons; sim: scripted or 0)
  // The gamepad's actions (core/pilot_actions.hpp; sim: scripted presses or none).
  ArmRequest arm_request{ArmRequest::kNone};  ///< newest arming request
  std::uint32_t arm_requests{0};              ///< arming requests since start
  std::uint32_t arm_refused{0};               ///< arm chords refused (sticks off centre)
  std::uint32_t markers{0};                   ///< marker presses since start
  double speed_gain{1.0};                     ///< speed gain step, (0, 1] (the loop applies it to V)
  HapticOutput haptic;                        ///< the motor's force and the guidance weight
};

/// Copies a PadActions cycle into the outputs (the part both devices share).
inline void put_pad_actions(const PadActionOutputs& a, DeviceOutputs& out) {
  out.mode_toggles = a.mode_toggles;
  out.arm_request = a.arm.request;
  out.arm_requests = a.arm.request_count;
  out.arm_refused = a.arm.refused;
  out.markers = a.markers;
  out.speed_gain = a.speed_gain;
}

class Device {
 public:
  virtual ~Device() = default;
  /// Loop thread, before the first step. Throws std::runtime_error when the device cannot
  /// work at all (not for a missing joystick: that is waited for).
  virtual void start() {}
  /// One cycle; never blocks, allocates or throws.
  virtual DeviceOutputs step(const DeviceInputs& in) = 0;
  /// Loop thread, after the last step: releases the motor and the device.
  virtual void stop() {}
};

}  // namespace cohelm::haptic_console
