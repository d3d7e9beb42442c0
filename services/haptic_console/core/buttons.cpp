#include "services/haptic_console/core/buttons.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "services/haptic_console/core/param_check.hpp"

namespace cohelm::haptic_console {

namespace {

constexpr std::array<std::string_view, kPadButtons> kNames{"a",
                                                           "b",
                                                           "x",
                                                           "y",
                                                           "back",
                                                           "guide",
                                                           "start",
                                                           "leftstick",
                                                           "rightstick",
                                                           "leftshoulder",
                                                           "rightshoulder",
                                                           "dpup",
                                                           "dpdown",
                                                           "dpleft",
                                                           "dpright",
                                                           "misc1",
                                                           "paddle1",
                                                           "paddle2",
                                                           "paddle3",
                                                           "paddle4",
                                                           "touchpad"};

int index_of(const std::string& name, const char* key) {
  if (name.empty()) return -1;
  const std::optional<PadButton> b = pad_button_from_name(name);
  if (!b)
    throw std::invalid_argument(
        "buttons." + std::string(key) + ": '" + name +
        "' is not an SDL GameController button name (a, b, x, y, back, guide, start, leftstick, rightstick, "
        "leftshoulder, rightshoulder, dpup, dpdown, dpleft, dpright, misc1, paddle1-4, touchpad)");
  return static_cast<int>(*b);
}

}  // namespace

std::string_view pad_button_name(PadButton b) {
  const auto i = static_cast<std::size_t>(b);
  return i < kNames.size() ? kNames[i] : std::string_view("?");
}

std::optional<PadButton> pad_button_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kNames.size(); ++i)
    if (kNames[i] == name) return static_cast<PadButton>(i);
  return std::nullopt;
}

ButtonLogic::ButtonLogic(const ButtonParams& p) : p_(p) {
  const char* w = "buttons";
  arm_a_ = index_of(p.arm_a, "arm_a");
  arm_b_ = index_of(p.arm_b, "arm_b");
  disarm_ = index_of(p.disarm, "disarm");
  assist_ = index_of(p.assist_off, "assist_off");
  mode_ = index_of(p.mode_toggle, "mode_toggle");
  marker_ = index_of(p.marker, "marker");
  up_ = index_of(p.gain_up, "gain_up");
  down_ = index_of(p.gain_down, "gain_down");
  require((arm_a_ < 0) == (arm_b_ < 0), w, "arm_a and arm_b both set or both empty");
  require(arm_a_ < 0 || arm_a_ != arm_b_, w, "arm_a and arm_b are two different buttons");
  for (int other : {disarm_, assist_, mode_, marker_, up_, down_})
    require(other < 0 || (other != arm_a_ && other != arm_b_), w,
            "the arm chord's buttons have no other action");
  const std::array<int, 6> single{disarm_, assist_, mode_, marker_, up_, down_};
  for (std::size_t i = 0; i < single.size(); ++i)
    for (std::size_t j = i + 1; j < single.size(); ++j)
      require(single[i] < 0 || single[i] != single[j], w, "each button has one action");
  require(in_range(p.debounce_s, 0.0, 0.2), w, "debounce_s in [0, 0.2]");
  require(p.chord_window_s > 0.0 && p.chord_window_s <= 2.0, w, "chord_window_s in (0, 2]");
  require(in_range(p.chord_hold_s, 0.0, 5.0), w, "chord_hold_s in [0, 5]");
  require(p.gain_steps >= 1 && p.gain_steps <= 10, w, "gain_steps in [1, 10]");
  require(p.gain_start >= 1 && p.gain_start <= p.gain_steps, w, "gain_start in [1, gain_steps]");
  out_.gain_step = p.gain_start;
  out_.gain = static_cast<double>(p.gain_start) / p.gain_steps;
}

bool ButtonLogic::rising(int b, std::uint32_t before) const {
  if (b < 0) return false;
  const std::uint32_t bit = 1u << b;
  return (out_.pressed & bit) != 0 && (before & bit) == 0;
}

const ButtonOutputs& ButtonLogic::step(double t_s, std::uint32_t pressed) {
  if (!std::isfinite(t_s)) t_s = last_t_;
  if (!started_) {
    started_ = true;
    last_t_ = t_s;
  }
  t_s = std::max(t_s, last_t_);
  last_t_ = t_s;

  const std::uint32_t before = out_.pressed;
  for (std::size_t i = 0; i < kPadButtons; ++i) {
    Btn& b = b_[i];
    const bool raw = (pressed >> i & 1u) != 0;
    if (raw != b.raw) {
      b.raw = raw;
      b.raw_since = t_s;
    }
    if (b.raw != b.stable && t_s - b.raw_since >= p_.debounce_s) {
      b.stable = b.raw;
      if (b.stable) b.pressed_at = t_s;
    }
    if (b.stable) {
      out_.pressed |= 1u << i;
    } else {
      out_.pressed &= ~(1u << i);
    }
  }

  out_.assist_off = assist_ >= 0 && b_[static_cast<std::size_t>(assist_)].stable;
  if (rising(disarm_, before)) ++out_.disarms;
  if (rising(mode_, before)) ++out_.mode_toggles;
  if (rising(marker_, before)) ++out_.markers;
  if (rising(up_, before)) out_.gain_step = std::min(p_.gain_steps, out_.gain_step + 1);
  if (rising(down_, before)) out_.gain_step = std::max(1, out_.gain_step - 1);
  out_.gain = static_cast<double>(out_.gain_step) / p_.gain_steps;

  if (arm_a_ >= 0) {
    const Btn& a = b_[static_cast<std::size_t>(arm_a_)];
    const Btn& b = b_[static_cast<std::size_t>(arm_b_)];
    if (!a.stable || !b.stable) {
      chord_fired_ = false;
    } else if (!chord_fired_ && std::abs(a.pressed_at - b.pressed_at) <= p_.chord_window_s &&
               t_s - std::max(a.pressed_at, b.pressed_at) >= p_.chord_hold_s) {
      chord_fired_ = true;
      ++out_.arm_toggles;
    }
  }
  return out_;
}

void ButtonLogic::release_all(double t_s) {
  for (Btn& b : b_) b = Btn{false, false, t_s, 0.0};
  out_.pressed = 0;
  out_.assist_off = false;
  chord_fired_ = false;
}

}  // namespace cohelm::haptic_console
