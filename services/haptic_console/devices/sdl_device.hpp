// A real joystick or gamepad through SDL2: the lateral axis is the stick angle phi_y (its
// full deflection = the yaw map's travel phi_max), the longitudinal axis is stick_x. A device
// SDL has a GameController mapping for (its built-in database, or sdl.mapping_file) is opened
// as a GameController: axes and buttons by SDL's names (axis 0 = leftx, 1 = lefty, ...;
// buttons as core/buttons.hpp names them), the same on every pad; any other joystick is read
// raw (axis i, button i as PadButton i). The pressed set runs ButtonLogic and PilotArm
// (core/pilot_actions.hpp) on the loop thread: assist-off (held), mode toggle, marker, speed
// gain steps, the arm chord and the disarm button. The
// guidance force is rendered with SDL's haptic API: one SDL_HAPTIC_CONSTANT effect, its
// level set from HapticController's motor force over the device's force at full level
// (SdlParams::force_max_n), updated whenever that level changes.
//
// Force direction: SDL states a Cartesian direction as where the force comes FROM, with +x
// to the east (right). The effect uses dir = (+1, 0): a positive level comes from the right
// and pushes the stick LEFT, the sign of a positive motor force (stick_model.hpp). A device
// wired the other way is fixed with force_invert.
//
// Arming: with require_arm the input is held at zero (stick_x 0, phi_y 0, no assist-off,
// centring force only) after start and after every re-plug until the arm chord is held with
// both axes near the centre (which also asks the vehicle to arm); the chord while the
// vehicle is armed, or the disarm button, disarms both. A device without force feedback
// runs as a plain joystick (one kNoForceFeedback event per connection). Unplugging it
// (SDL_JOYDEVICEREMOVED) zeroes the input with device_ok = false (control's dead man),
// releases the force and waits for a device to be plugged in again.
//
// Threads: every SDL call happens on one thread. With io_thread (the default) that is the
// device's own thread, polling at io_rate_hz and exchanging the latest reading and force
// with the loop through Latest<> mailboxes; without it, the loop thread itself pumps SDL
// in step(). Why the default is a thread: services/haptic_console/README.md (measured).
// pop_event() and the timings are for one other thread (the DDS thread).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "services/haptic_console/core/buttons.hpp"
#include "services/haptic_console/core/haptic_controller.hpp"
#include "services/haptic_console/core/pilot_actions.hpp"
#include "services/haptic_console/core/speed_map.hpp"
#include "services/haptic_console/core/yaw_map.hpp"
#include "services/haptic_console/devices/device.hpp"
#include "services/haptic_console/devices/mailbox.hpp"

namespace cohelm::haptic_console {

struct SdlParams {
  /// SDL device index to use; -1: the first joystick whose name contains name_contains.
  /// Default -1, range [-1, 63].
  int device_index{-1};
  /// Substring of the joystick name to accept (case-sensitive); default "" (any).
  std::string name_contains{};
  /// Axis giving phi_y; default 0, range [0, 15].
  int lateral_axis{0};
  /// Negate the lateral axis (SDL's axis 0 is > 0 to the RIGHT; phi_y is > 0 LEFT); default true.
  bool lateral_invert{true};
  /// Axis giving stick_x; default 1, range [0, 15].
  int longitudinal_axis{1};
  /// Negate the longitudinal axis (SDL's axis 1 is > 0 pulled BACK; stick_x is > 0 forward);
  /// default true.
  bool longitudinal_invert{true};
  /// Dead band of both axes around the centre, as a share of full deflection (the output
  /// is rescaled so it stays continuous); default 0.02, range [0, 0.5), 1.
  double axis_deadband{0.02};
  /// SDL GameController mapping file (the format of SDL's gamecontrollerdb.txt) loaded
  /// before any device is opened; default "" (SDL's built-in mappings only). A file that
  /// cannot be read or holds no valid mapping fails start().
  std::string mapping_file{};
  /// Input held at zero until armed (see above); default true.
  bool require_arm{true};
  /// Both axes within this share of full deflection to arm; default 0.1, range (0, 1], 1.
  double arm_centre_max{0.1};
  /// Force at the grip at full effect level (the device's motor), for the level mapping;
  /// default 3.5, range (0, 50], N.
  double force_max_n{3.5};
  /// Negate the force; default false.
  bool force_invert{false};
  /// SDL on its own thread (true) or on the loop thread (false); default true.
  bool io_thread{true};
  /// Polling rate of the device thread; default 1000, range [100, 2000], Hz.
  double io_rate_hz{1000.0};
  /// A reading from the device thread older than this counts as a device error
  /// (device_ok false, force released); default 0.05, range [0.005, 1], s.
  double reading_timeout_s{0.05};
  /// Low-pass time constant of the stick rate estimate (differentiated position); default
  /// 0.005, range [0, 0.1], s.
  double rate_filter_tc_s{0.005};
};

/// What the SDL side reports to the DDS thread, for its log.
struct SdlEvent {
  enum class Kind : std::uint8_t {
    kConnected,
    kRemoved,
    kForceFeedback,
    kNoForceFeedback,
    kMappings,
    kError
  };
  Kind kind{Kind::kError};
  char text[120]{};  ///< device name, reason or SDL error, NUL-terminated
};

/// Cost of the SDL calls, written by the SDL thread, readable from any thread.
struct SdlTimings {
  std::atomic<std::uint64_t> polls{0};  ///< SDL_PumpEvents + event handling + reads
  std::atomic<double> poll_max_us{0.0};
  std::atomic<double> poll_sum_us{0.0};
  std::atomic<std::uint64_t> updates{0};  ///< SDL_HapticUpdateEffect calls
  std::atomic<double> update_max_us{0.0};
  std::atomic<double> update_sum_us{0.0};
};

/// The joystick state as one poll read it (normalised, after inversion and dead band).
struct SdlReading {
  double t_s{-1.0};  ///< monotonic time of the poll, s (< 0: none yet)
  bool connected{false};
  double lateral{0.0};           ///< -1..1, > 0 left
  double lateral_rate_1_s{0.0};  ///< filtered rate of `lateral`, 1/s
  double longitudinal{0.0};      ///< -1..1, > 0 forward
  std::uint32_t buttons{0};      ///< pressed set, bit i = PadButton i
  bool game_controller{false};   ///< opened through a GameController mapping
};

class SdlJoystick;

class SdlDevice : public Device {
 public:
  /// Throws std::invalid_argument when a parameter is out of range.
  SdlDevice(const SdlParams& p, const HapticParams& haptic, const SpeedMapParams& speed,
            const YawMapParams& yaw, const ButtonParams& buttons = {});
  ~SdlDevice() override;
  SdlDevice(const SdlDevice&) = delete;
  SdlDevice& operator=(const SdlDevice&) = delete;

  /// Initialises SDL's joystick (and, if it can, haptic) subsystem, on the loop thread or
  /// the device thread. Throws std::runtime_error when the joystick subsystem fails.
  void start() override;
  DeviceOutputs step(const DeviceInputs& in) override;
  void stop() override;

  /// DDS thread: the next event to log, if any.
  bool pop_event(SdlEvent& e) { return events_.pop(e); }
  /// Any thread.
  const SdlTimings& timings() const { return timings_; }
  std::uint32_t no_force_feedback() const { return no_ff_.load(std::memory_order_relaxed); }
  std::uint32_t connects() const { return connects_.load(std::memory_order_relaxed); }
  std::uint32_t removals() const { return removals_.load(std::memory_order_relaxed); }
  const SdlParams& params() const { return p_; }

 private:
  friend class SdlJoystick;
  void io_main();
  void emit(SdlEvent::Kind k, const char* text);

  SdlParams p_;
  HapticController haptic_;
  SpeedMap speed_;
  YawMap yaw_;
  SpscRing<SdlEvent, 32> events_;
  SdlTimings timings_;
  std::atomic<std::uint32_t> no_ff_{0};
  std::atomic<std::uint32_t> connects_{0};
  std::atomic<std::uint32_t> removals_{0};
  std::unique_ptr<SdlJoystick> joy_;  // used by exactly one thread (see the header)

  // io_thread mode
  Latest<SdlReading> reading_box_;
  Latest<double> force_box_;
  std::thread io_;
  std::atomic<bool> io_stop_{false};
  std::atomic<int> io_state_{0};  // 0 starting, 1 running, -1 failed
  std::string io_error_;          // set before io_state_ = -1

  // loop-side state
  PadActions actions_;
};

}  // namespace cohelm::haptic_console
