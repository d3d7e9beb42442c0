// The gamepad's buttons as the pilot's actions: pure logic over the pressed-button set and
// the time (no SDL, no clock). Buttons are named as SDL's GameController names them, so a
// mapping reads the same on every pad SDL knows ("a", "start", "leftshoulder", ...).
//
// Per cycle step(t, pressed): every button is debounced (a change counts once it has held for
// debounce_s); then
//   - arm chord: two buttons pressed together (the second within chord_window_s of the
//     first) and both held for chord_hold_s -> one arm toggle; another needs a release.
//     A deliberate act, as QGroundControl asks for arming; one button alone does nothing.
//   - assist_off: held = the assistance is held off.
//   - disarm, mode_toggle, marker, gain_up, gain_down: one count per press (after debouncing).
// The chord's buttons take no other action. Counters only grow, so a reader that sees them
// change knows how many presses happened (none is lost between samples).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace cohelm::haptic_console {

/// SDL_GameControllerButton's order (SDL 2.0.14+), so a bit index is SDL's button number.
enum class PadButton : std::uint8_t {
  kA,
  kB,
  kX,
  kY,
  kBack,
  kGuide,
  kStart,
  kLeftStick,
  kRightStick,
  kLeftShoulder,
  kRightShoulder,
  kDpadUp,
  kDpadDown,
  kDpadLeft,
  kDpadRight,
  kMisc1,
  kPaddle1,
  kPaddle2,
  kPaddle3,
  kPaddle4,
  kTouchpad,
  kCount
};
inline constexpr std::size_t kPadButtons = static_cast<std::size_t>(PadButton::kCount);

/// SDL's name of a button ("a", "dpup", ...), and back; nullopt for an unknown name.
std::string_view pad_button_name(PadButton b);
std::optional<PadButton> pad_button_from_name(std::string_view name);

struct ButtonParams {
  /// Names of the buttons (SDL GameController names; "" = no button for the action).
  std::string arm_a{"start"};
  std::string arm_b{"back"};
  std::string disarm{"b"};
  std::string assist_off{"leftshoulder"};
  std::string mode_toggle{"y"};
  std::string marker{"x"};
  std::string gain_up{"dpup"};
  std::string gain_down{"dpdown"};
  /// A state change counts after holding this long; default 0.02, range [0, 0.2], s.
  double debounce_s{0.02};
  /// The chord's second button within this of the first; default 0.3, range (0, 2], s.
  double chord_window_s{0.3};
  /// Both chord buttons held this long to act; default 0.5, range [0, 5], s.
  double chord_hold_s{0.5};
  /// Number of speed gain steps (gain = step / steps); default 5, range [1, 10].
  int gain_steps{5};
  /// Step at start; default 5 (full speed), range [1, gain_steps].
  int gain_start{5};
};

/// What the buttons did so far.
struct ButtonOutputs {
  bool assist_off{false};        ///< held (debounced)
  std::uint32_t arm_toggles{0};  ///< completed arm chords
  std::uint32_t disarms{0};      ///< disarm button presses
  std::uint32_t mode_toggles{0};
  std::uint32_t markers{0};
  int gain_step{0};          ///< 1..gain_steps
  double gain{1.0};          ///< gain_step / gain_steps
  std::uint32_t pressed{0};  ///< debounced pressed set, bit i = PadButton i
};

class ButtonLogic {
 public:
  /// Throws std::invalid_argument naming the rule (unknown name, a chord button with
  /// another action, the two chord buttons equal, ranges).
  explicit ButtonLogic(const ButtonParams& p);

  /// One cycle at time t_s with the raw pressed set (bit i = PadButton i). Never allocates
  /// or throws; a time going backwards is treated as no time passing.
  const ButtonOutputs& step(double t_s, std::uint32_t pressed);
  const ButtonOutputs& outputs() const { return out_; }
  /// Everything released, counters kept (a re-plugged pad).
  void release_all(double t_s);

 private:
  struct Btn {
    bool stable{false};  // debounced state
    bool raw{false};
    double raw_since{0.0};   // when raw last changed
    double pressed_at{0.0};  // when stable last went down
  };
  bool rising(int b, std::uint32_t before) const;

  ButtonParams p_;
  int arm_a_{-1}, arm_b_{-1}, disarm_{-1}, assist_{-1}, mode_{-1}, marker_{-1}, up_{-1}, down_{-1};
  std::array<Btn, kPadButtons> b_{};
  double last_t_{0.0};
  bool started_{false};
  bool chord_fired_{false};
  ButtonOutputs out_;
};

}  // namespace cohelm::haptic_console
