// What the pilot's buttons ask of the vehicle and the console: ButtonLogic's counters
// (core/buttons.hpp) turned into the arming requests that operator/input carries, and the
// console's own input arming. Pure (no SDL, no DDS, no clock).
//
// Arming (a deliberate act, as QGroundControl asks):
//   - the arm chord while the vehicle is known disarmed (or the console's input is not armed):
//     with both sticks centred -> ARM request and the input is armed; off centre -> refused
//     (counted), nothing requested;
//   - the arm chord while the vehicle is known armed and the input is armed -> DISARM;
//   - the disarm button -> DISARM at once, whatever the sticks or the vehicle state say
//     (disarming is never blocked); the input is disarmed with it;
//   - a device that disconnects disarms the input (zero input; control's dead man) but asks
//     nothing of the vehicle.
// Every request adds 1 to request_count, so a repeated request (ARM, ARM) is still new.
// Value type; not thread-safe.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "services/haptic_console/core/buttons.hpp"

namespace cohelm::haptic_console {

/// Mirrors input.idl's ArmRequest (same order; pinned by static_asserts in the node).
enum class ArmRequest : std::uint8_t { kNone, kArm, kDisarm };

/// "none", "arm", "disarm".
std::string_view arm_request_name(ArmRequest r);

struct PilotArmParams {
  /// The console's input is zero until the arm chord (after start and every re-plug); false:
  /// live whenever the device is connected. Default true.
  bool require_arm{true};
};

/// One cycle's inputs, from ButtonLogic and the device.
struct PilotArmInputs {
  bool connected{false};              ///< the device is present
  bool sticks_centred{false};         ///< both axes near the centre
  std::uint32_t arm_chords{0};        ///< ButtonOutputs::arm_toggles (monotonic)
  std::uint32_t disarm_presses{0};    ///< ButtonOutputs::disarms (monotonic)
  std::optional<bool> vehicle_armed;  ///< fresh vehicle/state armed; nullopt: unknown
};

struct PilotArmState {
  bool input_armed{false};
  ArmRequest request{ArmRequest::kNone};  ///< newest request
  std::uint32_t request_count{0};         ///< requests so far
  std::uint32_t refused{0};               ///< chords refused because the sticks were off centre
};

class PilotArm {
 public:
  explicit PilotArm(const PilotArmParams& p = {}) : p_(p) {}
  /// One cycle; never throws or allocates.
  const PilotArmState& step(const PilotArmInputs& in);
  const PilotArmState& state() const { return s_; }

 private:
  void request(ArmRequest r);

  PilotArmParams p_;
  PilotArmState s_;
  bool started_{false};
  bool was_connected_{false};
  std::uint32_t chords_seen_{0};
  std::uint32_t disarms_seen_{0};
};

/// What a device reports of its buttons in one cycle.
struct PadActionOutputs {
  bool assist_off{false};         ///< held
  std::uint32_t mode_toggles{0};  ///< presses since start
  std::uint32_t markers{0};       ///< presses since start
  double speed_gain{1.0};         ///< (0, 1]
  PilotArmState arm;
};

/// ButtonLogic and PilotArm together, as both devices run them on the loop thread.
class PadActions {
 public:
  /// Throws std::invalid_argument as ButtonLogic does.
  PadActions(const ButtonParams& b, const PilotArmParams& a) : logic_(b), arm_(a) {}
  /// One cycle at t_s with the raw pressed set (0 while disconnected). Never throws or allocates.
  PadActionOutputs step(double t_s, std::uint32_t pressed, bool connected, bool sticks_centred,
                        std::optional<bool> vehicle_armed);

 private:
  ButtonLogic logic_;
  PilotArm arm_;
  bool was_connected_{false};
};

/// One scripted press of the simulated device's buttons (for tests and demos): the buttons
/// (bits as in ButtonLogic) held from at_s for hold_s, seconds since the device started.
struct ScriptedPress {
  double at_s{0.0};
  double hold_s{0.0};
  std::uint32_t buttons{0};
};

/// Parses "T NAME[+NAME..] HOLD; ..." (T and HOLD in s, NAME as core/buttons.hpp names them),
/// e.g. "2 start+back 0.8; 5 b 0.1". Empty text: no presses. nullopt with `why` on a
/// malformed entry (unknown name, negative or non-finite time).
std::optional<std::vector<ScriptedPress>> parse_button_script(std::string_view text, std::string* why);

/// The buttons a script holds at time t_s (bit i = PadButton i).
std::uint32_t scripted_buttons(const std::vector<ScriptedPress>& script, double t_s);

}  // namespace cohelm::haptic_console
