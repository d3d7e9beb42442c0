// The buttons' requests (core/pilot_actions.hpp): the chord's meaning by the vehicle's state,
// the disarm button never blocked, off-centre refusals, re-plugs, and the button script.
#include <gtest/gtest.h>

#include "services/haptic_console/core/pilot_actions.hpp"

using namespace cohelm::haptic_console;

namespace {
PilotArmInputs in(std::uint32_t chords, std::uint32_t disarms, std::optional<bool> vehicle,
                  bool centred = true, bool connected = true) {
  return {connected, centred, chords, disarms, vehicle};
}
}  // namespace

TEST(PilotArm, TheChordArmsADisarmedVehicleAndDisarmsAnArmedOne) {
  PilotArm a;
  EXPECT_FALSE(a.step(in(0, 0, false)).input_armed) << "held at zero after start";
  PilotArmState s = a.step(in(1, 0, false));
  EXPECT_TRUE(s.input_armed);
  EXPECT_EQ(s.request, ArmRequest::kArm);
  EXPECT_EQ(s.request_count, 1u);
  s = a.step(in(1, 0, true));
  EXPECT_EQ(s.request_count, 1u) << "nothing new";
  s = a.step(in(2, 0, true, false));
  EXPECT_EQ(s.request, ArmRequest::kDisarm) << "sticks anywhere";
  EXPECT_FALSE(s.input_armed);
  EXPECT_EQ(s.request_count, 2u);
  s = a.step(in(3, 0, std::nullopt));
  EXPECT_EQ(s.request, ArmRequest::kArm) << "vehicle state unknown: the chord arms";
}

TEST(PilotArm, OffCentreChordsAreRefusedAndTheDisarmButtonIsNeverBlocked) {
  PilotArm a;
  a.step(in(0, 0, false));
  PilotArmState s = a.step(in(1, 0, false, false));
  EXPECT_EQ(s.refused, 1u);
  EXPECT_EQ(s.request_count, 0u);
  EXPECT_FALSE(s.input_armed);
  s = a.step(in(1, 1, std::nullopt, false));
  EXPECT_EQ(s.request, ArmRequest::kDisarm) << "off centre, state unknown, input not armed";
  s = a.step(in(1, 2, false, false));
  EXPECT_EQ(s.request_count, 2u) << "DISARM again: a new request";
  s = a.step(in(2, 3, false));
  EXPECT_EQ(s.request, ArmRequest::kDisarm) << "in one cycle the disarm button wins over a chord";
  EXPECT_EQ(s.request_count, 3u);
}

TEST(PilotArm, ARePlugHoldsTheInputAndAsksNothingOfTheVehicle) {
  PilotArm a;
  a.step(in(0, 0, false));
  EXPECT_TRUE(a.step(in(1, 0, false)).input_armed);
  PilotArmState s = a.step(in(1, 0, true, true, false));
  EXPECT_FALSE(s.input_armed);
  EXPECT_EQ(s.request_count, 1u);
  EXPECT_FALSE(a.step(in(1, 0, true)).input_armed) << "back, but not armed";
  PilotArm live(PilotArmParams{false});
  EXPECT_TRUE(live.step(in(0, 0, true)).input_armed) << "require_arm false: live when connected";
  EXPECT_FALSE(live.step(in(0, 0, true, true, false)).input_armed);
}

TEST(PilotArm, PressesBeforeTheFirstCycleAreNoRequests) {
  PilotArm a;
  EXPECT_EQ(a.step(in(4, 2, false)).request_count, 0u);
}

TEST(ButtonScript, ParsesPressesAndHoldsThemForTheirTime) {
  std::string why;
  const auto s = parse_button_script(" 1 start+back 0.5 ;2.5 x 0.1;", &why);
  ASSERT_TRUE(s) << why;
  ASSERT_EQ(s->size(), 2u);
  const std::uint32_t chord =
      (1u << static_cast<int>(PadButton::kStart)) | (1u << static_cast<int>(PadButton::kBack));
  EXPECT_EQ(scripted_buttons(*s, 0.99), 0u);
  EXPECT_EQ(scripted_buttons(*s, 1.0), chord);
  EXPECT_EQ(scripted_buttons(*s, 1.49), chord);
  EXPECT_EQ(scripted_buttons(*s, 1.5), 0u);
  EXPECT_EQ(scripted_buttons(*s, 2.55), 1u << static_cast<int>(PadButton::kX));
  EXPECT_TRUE(parse_button_script("", &why)->empty());
  for (const char* bad :
       {"1 start", "x start 1", "1 start -1", "-1 a 1", "1 a 1 extra", "1 start+ 1", "nan a 1"})
    EXPECT_FALSE(parse_button_script(bad, &why)) << bad;
}

TEST(PadActions, ADisconnectReleasesHeldButtonsAtOnce) {
  ButtonParams b;
  PadActions p(b, PilotArmParams{false});
  const std::uint32_t held = 1u << static_cast<int>(PadButton::kLeftShoulder);
  double t = 0.0;
  PadActionOutputs o;
  for (int i = 0; i < 50; ++i) o = p.step(t += 1e-3, held, true, true, std::nullopt);
  EXPECT_TRUE(o.assist_off);
  o = p.step(t += 1e-3, held, false, true, std::nullopt);
  EXPECT_FALSE(o.assist_off) << "no debounce wait on a lost device";
  EXPECT_DOUBLE_EQ(o.speed_gain, 1.0);
}
