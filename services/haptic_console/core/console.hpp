// The console's 1 kHz cycle with the simulated device: haptic controller + stick model +
// the two stick maps. The node's loop calls step(dt, inputs) once per cycle and publishes
// from the outputs (OperatorInput: stick_x, phi_y_rad, speed_m_s, assist_off, device_ok,
// hand_force_n). With a real device (SDL) the node uses HapticController and the maps
// directly on the measured stick instead of StickModel.
//
// Order within a cycle, as on hardware: read the stick, compute the motor force from that
// reading, then the stick moves under motor + hand force for dt.
//
// Value type; not thread-safe (one owner, the loop).
#pragma once

#include <optional>

#include "services/haptic_console/core/haptic_controller.hpp"
#include "services/haptic_console/core/speed_map.hpp"
#include "services/haptic_console/core/stick_model.hpp"
#include "services/haptic_console/core/yaw_map.hpp"

namespace cohelm::haptic_console {

struct ConsoleParams {
  StickParams stick{};
  HapticParams haptic{};
  SpeedMapParams speed{};
  YawMapParams yaw{};
};

struct ConsoleInputs {
  double t_s{0.0};                         ///< monotonic time at the start of the cycle, s
  std::optional<GuidanceSample> guidance;  ///< latest guidance received, if any
  double hand_force_n{0.0};                ///< hand force on the lateral axis, > 0 left, N
  double hand_inertia_kg_m2{0.0};          ///< inertia the hand adds while holding, kg m^2
  double stick_x{0.0};                     ///< longitudinal axis, -1..1 (clamped)
  bool assist_off{false};                  ///< the assistance-off button is held
  bool device_ok{true};                    ///< false releases all motor force
};

struct ConsoleOutputs {
  StickState stick;           ///< lateral axis after the cycle
  HapticOutput haptic;        ///< what the motor did during the cycle
  double stick_x{0.0};        ///< longitudinal axis, clamped, non-finite -> 0, 1
  double speed_m_s{0.0};      ///< V = speed map of stick_x, m/s
  double omega_d_rad_s{0.0};  ///< h(phi_y), for the display, rad/s
  double hand_force_n{0.0};   ///< the hand force applied, N
  bool assist_off{false};
  bool device_ok{true};
};

class SimConsole {
 public:
  /// Throws std::invalid_argument when a parameter is out of its range, or when the stick's
  /// travel and the yaw map's travel differ.
  explicit SimConsole(const ConsoleParams& p = {});

  /// One cycle of dt_s (> 0, typically 1 ms). Non-positive or non-finite dt: no motion.
  ConsoleOutputs step(double dt_s, const ConsoleInputs& in);

  const StickState& stick() const { return stick_.state(); }
  StickModel& stick_model() { return stick_; }
  const YawMap& yaw_map() const { return yaw_; }
  const SpeedMap& speed_map() const { return speed_; }

 private:
  StickModel stick_;
  HapticController haptic_;
  SpeedMap speed_;
  YawMap yaw_;
};

}  // namespace cohelm::haptic_console
