#include "services/haptic_console/devices/sdl_device.hpp"

#include <SDL2/SDL.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <stdexcept>

#include "services/haptic_console/core/param_check.hpp"
#include "services/haptic_console/devices/mono_clock.hpp"
#include "services/haptic_console/devices/sdl_pad.hpp"

namespace cohelm::haptic_console {

namespace {

void atomic_max(std::atomic<double>& a, double v) {
  double cur = a.load(std::memory_order_relaxed);
  while (v > cur && !a.compare_exchange_weak(cur, v, std::memory_order_relaxed)) {
  }
}

void atomic_add(std::atomic<double>& a, double v) {
  // One writer thread: a load and a store suffice.
  a.store(a.load(std::memory_order_relaxed) + v, std::memory_order_relaxed);
}

// Axis value -> -1..1 with inversion and a rescaled dead band.
double normalise_axis(Sint16 raw, bool invert, double deadband) {
  double x = std::clamp(static_cast<double>(raw) / 32767.0, -1.0, 1.0);
  if (invert) x = -x;
  const double a = std::abs(x);
  if (a <= deadband) return 0.0;
  return std::copysign((a - deadband) / (1.0 - deadband), x);
}

// Centring only: what a disarmed stick gets instead of the guidance.
const std::optional<GuidanceSample> kNoGuidance;

}  // namespace

// All SDL state and calls; used by one thread only (SdlDevice's header).
class SdlJoystick {
 public:
  SdlJoystick(SdlDevice& owner, const SdlParams& p) : dev_(owner), p_(p) {}
  ~SdlJoystick() { shutdown(); }
  SdlJoystick(const SdlJoystick&) = delete;
  SdlJoystick& operator=(const SdlJoystick&) = delete;

  void init() {
    // SDL must not take SIGINT/SIGTERM from the runtime (which waits for them itself), and
    // there is no window whose focus could gate joystick events.
    SDL_SetHint(SDL_HINT_NO_SIGNAL_HANDLERS, "1");
    SDL_SetHint(SDL_HINT_JOYSTICK_ALLOW_BACKGROUND_EVENTS, "1");
    // The GameController subsystem brings up the joystick one with it.
    if (SDL_InitSubSystem(SDL_INIT_GAMECONTROLLER) != 0) {
      throw std::runtime_error(std::string("SDL game controller subsystem: ") + SDL_GetError());
    }
    joystick_up_ = true;
    if (!p_.mapping_file.empty()) {
      std::string why;
      const int n = load_pad_mappings(p_.mapping_file, &why);
      if (n < 0) throw std::runtime_error("sdl.mapping_file: " + why);
      char msg[120];
      std::snprintf(msg, sizeof msg, "%d mapping(s) for this platform from the mapping file", n);
      dev_.emit(SdlEvent::Kind::kMappings, msg);
    }
    if (SDL_InitSubSystem(SDL_INIT_HAPTIC) == 0) {
      haptic_up_ = true;
    } else {
      haptic_error_ = std::string("SDL haptic subsystem: ") + SDL_GetError();
    }
    for (int i = 0; i < SDL_NumJoysticks() && js_ == nullptr; ++i) try_open(i);
  }

  void shutdown() {
    release();
    if (haptic_up_) SDL_QuitSubSystem(SDL_INIT_HAPTIC);
    if (joystick_up_) SDL_QuitSubSystem(SDL_INIT_GAMECONTROLLER);
    haptic_up_ = joystick_up_ = false;
  }

  SdlReading poll(double t_s) {
    const double t0 = mono_now_s();
    SDL_Event e;
    SDL_PumpEvents();
    while (SDL_PollEvent(&e) == 1) {
      switch (e.type) {
        case SDL_JOYDEVICEADDED:
          if (js_ == nullptr) try_open(e.jdevice.which);
          break;
        case SDL_JOYDEVICEREMOVED:
          if (js_ != nullptr && e.jdevice.which == id_) lost("unplugged");
          break;
        default:
          break;
      }
    }
    if (js_ != nullptr && SDL_JoystickGetAttached(js_) == SDL_FALSE) lost("detached");

    const double prev_t = r_.t_s;
    const double prev_lat = r_.lateral;
    r_.t_s = t_s;
    r_.connected = js_ != nullptr;
    r_.game_controller = pad_ != nullptr;
    if (js_ != nullptr) {
      r_.lateral = normalise_axis(axis(p_.lateral_axis), p_.lateral_invert, p_.axis_deadband);
      r_.longitudinal = normalise_axis(axis(p_.longitudinal_axis), p_.longitudinal_invert, p_.axis_deadband);
      r_.buttons = buttons();
      const double dt = t_s - prev_t;
      if (fresh_ || !(dt > 0.0)) {
        r_.lateral_rate_1_s = 0.0;
      } else {
        const double raw_rate = (r_.lateral - prev_lat) / dt;
        r_.lateral_rate_1_s += dt / (p_.rate_filter_tc_s + dt) * (raw_rate - r_.lateral_rate_1_s);
      }
      fresh_ = false;
    } else {
      r_.lateral = r_.longitudinal = r_.lateral_rate_1_s = 0.0;
      r_.buttons = 0;
    }
    const double us = (mono_now_s() - t0) * 1e6;
    SdlTimings& tm = dev_.timings_;
    tm.polls.fetch_add(1, std::memory_order_relaxed);
    atomic_max(tm.poll_max_us, us);
    atomic_add(tm.poll_sum_us, us);
    return r_;
  }

  /// level -1..1 of the effect's full scale.
  void set_force(double level) {
    if (effect_ < 0) return;
    const auto q = static_cast<Sint16>(std::lround(std::clamp(level, -1.0, 1.0) * 32767.0));
    if (q == effect_data_.constant.level) return;  // the device already renders it
    effect_data_.constant.level = q;
    const double t0 = mono_now_s();
    const int rc = SDL_HapticUpdateEffect(haptic_, effect_, &effect_data_);
    const double us = (mono_now_s() - t0) * 1e6;
    SdlTimings& tm = dev_.timings_;
    tm.updates.fetch_add(1, std::memory_order_relaxed);
    atomic_max(tm.update_max_us, us);
    atomic_add(tm.update_sum_us, us);
    if (rc != 0) {
      ++update_errors_;
      if (update_errors_ == 1) dev_.emit(SdlEvent::Kind::kError, SDL_GetError());
    }
  }

 private:
  Sint16 axis(int a) const {
    return pad_ != nullptr ? SDL_GameControllerGetAxis(pad_, static_cast<SDL_GameControllerAxis>(a))
                           : SDL_JoystickGetAxis(js_, a);
  }

  // Raw joysticks: button i counts as PadButton i.
  std::uint32_t buttons() const {
    if (pad_ != nullptr) return pad_buttons(pad_);
    std::uint32_t m = 0;
    const int n = std::min(SDL_JoystickNumButtons(js_), static_cast<int>(kPadButtons));
    for (int b = 0; b < n; ++b)
      if (SDL_JoystickGetButton(js_, b) != 0) m |= 1u << b;
    return m;
  }

  void try_open(int index) {
    if (p_.device_index >= 0 && index != p_.device_index) return;
    const char* name = SDL_JoystickNameForIndex(index);
    const std::string n = name != nullptr ? name : "";
    if (!p_.name_contains.empty() && n.find(p_.name_contains) == std::string::npos) return;
    SDL_GameController* pad =
        SDL_IsGameController(index) == SDL_TRUE ? SDL_GameControllerOpen(index) : nullptr;
    SDL_Joystick* js = pad != nullptr ? SDL_GameControllerGetJoystick(pad) : SDL_JoystickOpen(index);
    if (js == nullptr) {
      dev_.emit(SdlEvent::Kind::kError, SDL_GetError());
      if (pad != nullptr) SDL_GameControllerClose(pad);
      return;
    }
    const int axes = pad != nullptr ? static_cast<int>(SDL_CONTROLLER_AXIS_MAX) : SDL_JoystickNumAxes(js);
    if (p_.lateral_axis >= axes || p_.longitudinal_axis >= axes) {
      char msg[120];
      std::snprintf(msg, sizeof msg, "'%s' has %d axes; lateral %d / longitudinal %d not there", n.c_str(),
                    axes, p_.lateral_axis, p_.longitudinal_axis);
      dev_.emit(SdlEvent::Kind::kError, msg);
      if (pad != nullptr) {
        SDL_GameControllerClose(pad);
      } else {
        SDL_JoystickClose(js);
      }
      return;
    }
    pad_ = pad;
    js_ = js;
    id_ = SDL_JoystickInstanceID(js);
    fresh_ = true;
    dev_.connects_.fetch_add(1, std::memory_order_relaxed);
    char msg[120];
    std::snprintf(msg, sizeof msg, "%s (%s)", n.c_str(),
                  pad != nullptr ? "GameController mapping" : "no GameController mapping: raw buttons");
    dev_.emit(SdlEvent::Kind::kConnected, msg);
    open_force();
  }

  void open_force() {
    const char* why = nullptr;
    if (!haptic_up_) {
      why = haptic_error_.c_str();
    } else if (SDL_JoystickIsHaptic(js_) != SDL_TRUE) {
      why = "the device has no force feedback";
    } else if ((haptic_ = SDL_HapticOpenFromJoystick(js_)) == nullptr) {
      why = SDL_GetError();
    } else if ((SDL_HapticQuery(haptic_) & SDL_HAPTIC_CONSTANT) == 0) {
      why = "the device has no constant-force effect";
    } else {
      const unsigned int features = SDL_HapticQuery(haptic_);
      // The console renders its own centring; the device's would add to it.
      if ((features & SDL_HAPTIC_AUTOCENTER) != 0) SDL_HapticSetAutocenter(haptic_, 0);
      if ((features & SDL_HAPTIC_GAIN) != 0) SDL_HapticSetGain(haptic_, 100);
      SDL_zero(effect_data_);
      effect_data_.type = SDL_HAPTIC_CONSTANT;
      effect_data_.constant.direction.type = SDL_HAPTIC_CARTESIAN;
      effect_data_.constant.direction.dir[0] = 1;  // comes from the right: a positive level pushes left
      effect_data_.constant.length = SDL_HAPTIC_INFINITY;
      effect_data_.constant.level = 0;
      effect_ = SDL_HapticNewEffect(haptic_, &effect_data_);
      if (effect_ < 0 || SDL_HapticRunEffect(haptic_, effect_, 1) != 0) why = SDL_GetError();
    }
    if (why != nullptr) {
      release_force();
      dev_.no_ff_.fetch_add(1, std::memory_order_relaxed);
      dev_.emit(SdlEvent::Kind::kNoForceFeedback, why);
      return;
    }
    dev_.emit(SdlEvent::Kind::kForceFeedback, SDL_HapticName(SDL_HapticIndex(haptic_)));
  }

  void release_force() {
    if (haptic_ != nullptr) {
      if (effect_ >= 0) {
        SDL_HapticStopEffect(haptic_, effect_);
        SDL_HapticDestroyEffect(haptic_, effect_);
      }
      SDL_HapticClose(haptic_);
    }
    haptic_ = nullptr;
    effect_ = -1;
    update_errors_ = 0;
  }

  void release() {
    release_force();
    if (pad_ != nullptr) {
      SDL_GameControllerClose(pad_);  // closes its joystick
    } else if (js_ != nullptr) {
      SDL_JoystickClose(js_);
    }
    pad_ = nullptr;
    js_ = nullptr;
    id_ = -1;
  }

  void lost(const char* why) {
    release();
    dev_.removals_.fetch_add(1, std::memory_order_relaxed);
    dev_.emit(SdlEvent::Kind::kRemoved, why);
  }

  SdlDevice& dev_;
  SdlParams p_;
  bool joystick_up_{false};
  bool haptic_up_{false};
  std::string haptic_error_;
  SDL_GameController* pad_{nullptr};  // set when opened through a mapping; owns js_ then
  SDL_Joystick* js_{nullptr};
  SDL_JoystickID id_{-1};
  SDL_Haptic* haptic_{nullptr};
  int effect_{-1};
  SDL_HapticEffect effect_data_{};
  std::uint32_t update_errors_{0};
  bool fresh_{true};
  SdlReading r_;
};

SdlDevice::SdlDevice(const SdlParams& p, const HapticParams& haptic, const SpeedMapParams& speed,
                     const YawMapParams& yaw, const ButtonParams& buttons)
    : p_(p), haptic_(haptic), speed_(speed), yaw_(yaw), actions_(buttons, PilotArmParams{p.require_arm}) {
  const char* w = "sdl";
  require(p.device_index >= -1 && p.device_index <= 63, w, "device_index in [-1, 63]");
  require(p.lateral_axis >= 0 && p.lateral_axis <= 15, w, "lateral_axis in [0, 15]");
  require(p.longitudinal_axis >= 0 && p.longitudinal_axis <= 15, w, "longitudinal_axis in [0, 15]");
  require(p.lateral_axis != p.longitudinal_axis, w, "lateral_axis and longitudinal_axis differ");
  require(p.axis_deadband >= 0.0 && p.axis_deadband < 0.5, w, "axis_deadband in [0, 0.5)");
  require(p.arm_centre_max > 0.0 && p.arm_centre_max <= 1.0, w, "arm_centre_max in (0, 1]");
  require(p.force_max_n > 0.0 && p.force_max_n <= 50.0, w, "force_max_n in (0, 50]");
  require(in_range(p.io_rate_hz, 100.0, 2000.0), w, "io_rate_hz in [100, 2000]");
  require(in_range(p.reading_timeout_s, 0.005, 1.0), w, "reading_timeout_s in [0.005, 1]");
  require(in_range(p.rate_filter_tc_s, 0.0, 0.1), w, "rate_filter_tc_s in [0, 0.1]");
}

SdlDevice::~SdlDevice() { stop(); }

void SdlDevice::emit(SdlEvent::Kind k, const char* text) {
  SdlEvent e;
  e.kind = k;
  std::snprintf(e.text, sizeof e.text, "%s", text != nullptr ? text : "");
  events_.push(e);
}

void SdlDevice::start() {
  if (!p_.io_thread) {
    joy_ = std::make_unique<SdlJoystick>(*this, p_);
    joy_->init();
    return;
  }
  io_stop_.store(false);
  io_state_.store(0);
  io_ = std::thread([this] { io_main(); });
  while (io_state_.load(std::memory_order_acquire) == 0) {
    timespec ts{0, 1000000};
    nanosleep(&ts, nullptr);
  }
  if (io_state_.load(std::memory_order_acquire) < 0) {
    io_.join();
    throw std::runtime_error(io_error_);
  }
}

void SdlDevice::io_main() {
  try {
    joy_ = std::make_unique<SdlJoystick>(*this, p_);
    joy_->init();
  } catch (const std::exception& e) {
    io_error_ = e.what();
    joy_.reset();
    io_state_.store(-1, std::memory_order_release);
    return;
  }
  io_state_.store(1, std::memory_order_release);
  const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / p_.io_rate_hz));
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  while (!io_stop_.load(std::memory_order_relaxed)) {
    reading_box_.write(joy_->poll(mono_now_s()));
    if (force_box_.read()) joy_->set_force(force_box_.current());
    const std::int64_t ns = static_cast<std::int64_t>(next.tv_nsec) + period_ns;
    next.tv_sec += static_cast<time_t>(ns / 1000000000);
    next.tv_nsec = static_cast<long>(ns % 1000000000);
    // After a stall poll once now rather than catching up with a burst of polls.
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    if (now.tv_sec > next.tv_sec || (now.tv_sec == next.tv_sec && now.tv_nsec > next.tv_nsec)) next = now;
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr) == EINTR) {
    }
  }
  joy_->set_force(0.0);
  joy_.reset();
}

void SdlDevice::stop() {
  if (io_.joinable()) {
    io_stop_.store(true);
    io_.join();
  } else if (joy_ != nullptr) {
    joy_->set_force(0.0);
    joy_.reset();
  }
}

DeviceOutputs SdlDevice::step(const DeviceInputs& in) {
  SdlReading r;
  if (!p_.io_thread && joy_ != nullptr) {  // joy_ belongs to the SDL thread otherwise
    r = joy_->poll(in.t_s);
  } else {
    reading_box_.read();
    r = reading_box_.current();
    // A device thread that stopped polling is a device error: release the force.
    if (!(r.t_s >= 0.0) || in.t_s - r.t_s > p_.reading_timeout_s) r.connected = false;
  }

  const bool centred =
      std::abs(r.lateral) <= p_.arm_centre_max && std::abs(r.longitudinal) <= p_.arm_centre_max;
  const PadActionOutputs a = actions_.step(in.t_s, r.buttons, r.connected, centred, in.vehicle_armed);
  const bool armed = a.arm.input_armed;

  const double phi_max = yaw_.params().phi_max_rad;
  const StickState stick{r.lateral * phi_max, r.lateral_rate_1_s * phi_max, 0};
  DeviceOutputs out;
  out.haptic = haptic_.step(in.t_s, in.dt_s, armed ? in.guidance : kNoGuidance, stick, r.connected);
  double level = r.connected ? out.haptic.motor_force_n / p_.force_max_n : 0.0;
  if (p_.force_invert) level = -level;
  if (!p_.io_thread && joy_ != nullptr) {  // joy_ belongs to the SDL thread otherwise
    joy_->set_force(level);
  } else {
    force_box_.write(level);
  }

  out.device_ok = r.connected;
  out.armed = armed;
  put_pad_actions(a, out);
  if (r.connected && armed) {
    out.stick_x = std::clamp(r.longitudinal, -1.0, 1.0);
    out.speed_m_s = speed_.speed(out.stick_x);
    out.phi_y_rad = stick.phi_rad;
    out.phi_rate_rad_s = stick.rate_rad_s;
    out.omega_d_rad_s = yaw_.omega(stick.phi_rad);
    out.assist_off = a.assist_off;
  }
  return out;
}

}  // namespace cohelm::haptic_console
