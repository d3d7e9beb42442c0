// The gamepad's button logic (core/buttons.hpp): debouncing, edges, holds, the two-button
// arm chord, the gain steps, and the mapping checks.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "services/haptic_console/core/buttons.hpp"

using namespace cohelm::haptic_console;

namespace {

std::uint32_t bit(PadButton b) { return 1u << static_cast<unsigned>(b); }

// Runs the logic at 1 kHz from t0 for dur seconds with `pressed` held.
const ButtonOutputs& hold(ButtonLogic& l, double& t, double dur, std::uint32_t pressed) {
  const int n = static_cast<int>(std::lround(dur * 1000.0));
  for (int i = 0; i < n; ++i) {
    t += 0.001;
    l.step(t, pressed);
  }
  return l.outputs();
}

}  // namespace

TEST(Buttons, NamesAreSdlsAndRoundTrip) {
  for (std::size_t i = 0; i < kPadButtons; ++i) {
    const auto b = static_cast<PadButton>(i);
    EXPECT_EQ(pad_button_from_name(pad_button_name(b)), b) << i;
  }
  EXPECT_EQ(pad_button_name(PadButton::kLeftShoulder), "leftshoulder");
  EXPECT_EQ(static_cast<int>(PadButton::kDpadUp), 11);  // SDL_CONTROLLER_BUTTON_DPAD_UP
  EXPECT_FALSE(pad_button_from_name("A").has_value()) << "names are SDL's, lower case";
}

TEST(Buttons, APressShorterThanTheDebounceTimeIsIgnored) {
  ButtonLogic l(ButtonParams{});
  double t = 0.0;
  hold(l, t, 0.1, 0);
  hold(l, t, 0.015, bit(PadButton::kY));  // bounce: 15 ms < 20 ms
  EXPECT_EQ(hold(l, t, 0.1, 0).mode_toggles, 0u);
  hold(l, t, 0.03, bit(PadButton::kY));
  EXPECT_EQ(l.outputs().mode_toggles, 1u);
  // Chatter while held (a 5 ms drop-out) is not a second press.
  hold(l, t, 0.005, 0);
  hold(l, t, 0.1, bit(PadButton::kY));
  EXPECT_EQ(l.outputs().mode_toggles, 1u);
  hold(l, t, 0.05, 0);
  hold(l, t, 0.05, bit(PadButton::kY));
  EXPECT_EQ(l.outputs().mode_toggles, 2u);
}

TEST(Buttons, EachPressCountsOnceAndHoldsAreLevels) {
  ButtonLogic l(ButtonParams{});
  double t = 0.0;
  for (int i = 0; i < 3; ++i) {
    hold(l, t, 0.05, bit(PadButton::kX));
    hold(l, t, 0.05, 0);
  }
  EXPECT_EQ(l.outputs().markers, 3u);
  EXPECT_FALSE(l.outputs().assist_off);
  hold(l, t, 0.05, bit(PadButton::kLeftShoulder));
  EXPECT_TRUE(l.outputs().assist_off);
  hold(l, t, 2.0, bit(PadButton::kLeftShoulder));
  EXPECT_TRUE(l.outputs().assist_off) << "held as long as the button is";
  EXPECT_EQ(l.outputs().markers, 3u);
  hold(l, t, 0.05, 0);
  EXPECT_FALSE(l.outputs().assist_off);
}

TEST(Buttons, GainStepsUpAndDownWithinTheRange) {
  ButtonParams p;
  p.gain_steps = 4;
  p.gain_start = 2;
  ButtonLogic l(p);
  double t = 0.0;
  EXPECT_DOUBLE_EQ(l.outputs().gain, 0.5);
  for (int i = 0; i < 5; ++i) {
    hold(l, t, 0.05, bit(PadButton::kDpadUp));
    hold(l, t, 0.05, 0);
  }
  EXPECT_EQ(l.outputs().gain_step, 4);
  EXPECT_DOUBLE_EQ(l.outputs().gain, 1.0);
  for (int i = 0; i < 9; ++i) {
    hold(l, t, 0.05, bit(PadButton::kDpadDown));
    hold(l, t, 0.05, 0);
  }
  EXPECT_EQ(l.outputs().gain_step, 1);
  EXPECT_DOUBLE_EQ(l.outputs().gain, 0.25);
}

TEST(Buttons, ArmingNeedsBothChordButtonsHeldTogether) {
  ButtonLogic l(ButtonParams{});  // start + back, 0.3 s window, 0.5 s hold
  double t = 0.0;
  const std::uint32_t chord = bit(PadButton::kStart) | bit(PadButton::kBack);
  // One button alone, however long: nothing.
  hold(l, t, 2.0, bit(PadButton::kStart));
  EXPECT_EQ(l.outputs().arm_toggles, 0u);
  // The second pressed 2 s after the first: not a chord.
  hold(l, t, 1.0, chord);
  EXPECT_EQ(l.outputs().arm_toggles, 0u);
  hold(l, t, 0.1, 0);
  // Together but released too early (0.3 s < 0.5 s): nothing.
  hold(l, t, 0.3, chord);
  hold(l, t, 0.1, 0);
  EXPECT_EQ(l.outputs().arm_toggles, 0u);
  // Together (second 0.1 s after the first) and held: one toggle at 0.5 s, not more.
  hold(l, t, 0.1, bit(PadButton::kBack));
  hold(l, t, 0.45, chord);
  EXPECT_EQ(l.outputs().arm_toggles, 0u) << "0.45 s after the second press";
  hold(l, t, 0.1, chord);
  EXPECT_EQ(l.outputs().arm_toggles, 1u);
  hold(l, t, 3.0, chord);
  EXPECT_EQ(l.outputs().arm_toggles, 1u) << "held on: still one";
  hold(l, t, 0.1, 0);
  hold(l, t, 0.6, chord);
  EXPECT_EQ(l.outputs().arm_toggles, 2u) << "released and again: the second toggle";
}

TEST(Buttons, TimeGoingBackwardsOrNonFiniteIsNoTimePassing) {
  ButtonLogic l(ButtonParams{});
  l.step(10.0, bit(PadButton::kY));
  l.step(5.0, bit(PadButton::kY));
  l.step(NAN, bit(PadButton::kY));
  EXPECT_EQ(l.outputs().mode_toggles, 0u) << "no debounce time has passed";
  l.step(10.03, bit(PadButton::kY));
  EXPECT_EQ(l.outputs().mode_toggles, 1u);
}

TEST(Buttons, ReleaseAllKeepsTheCounters) {
  ButtonLogic l(ButtonParams{});
  double t = 0.0;
  hold(l, t, 0.05, bit(PadButton::kX) | bit(PadButton::kLeftShoulder));
  l.release_all(t);
  EXPECT_FALSE(l.outputs().assist_off);
  EXPECT_EQ(l.outputs().pressed, 0u);
  EXPECT_EQ(l.outputs().markers, 1u);
  hold(l, t, 0.05, bit(PadButton::kX));
  EXPECT_EQ(l.outputs().markers, 2u) << "a press after the re-plug counts";
}

TEST(Buttons, MappingsAreChecked) {
  ButtonParams p;
  p.marker = "Z";
  EXPECT_THROW(ButtonLogic{p}, std::invalid_argument);
  p = ButtonParams{};
  p.mode_toggle = "start";  // a chord button
  EXPECT_THROW(ButtonLogic{p}, std::invalid_argument);
  p = ButtonParams{};
  p.arm_b = "start";
  EXPECT_THROW(ButtonLogic{p}, std::invalid_argument);
  p = ButtonParams{};
  p.arm_b = "";
  EXPECT_THROW(ButtonLogic{p}, std::invalid_argument);
  p.arm_a = "";
  EXPECT_NO_THROW(ButtonLogic{p}) << "no arm chord at all is allowed";
  p = ButtonParams{};
  p.gain_start = 7;
  EXPECT_THROW(ButtonLogic{p}, std::invalid_argument);
  p = ButtonParams{};
  p.marker = "";
  p.gain_up = "";
  EXPECT_NO_THROW(ButtonLogic{p});
}
