// The gamepad through SDL's GameController API with SDL's virtual joysticks (headless, no
// /dev/uinput): a pad SDL knows maps without configuration, one it does not know maps with a
// line from a mapping file, and the pressed set drives ButtonLogic (the arm chord, marker).
#include <SDL2/SDL.h>
#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "services/haptic_console/core/buttons.hpp"
#include "services/haptic_console/devices/sdl_pad.hpp"

namespace cohelm::haptic_console {
namespace {

class PadSubsystem {
 public:
  PadSubsystem() {
    SDL_SetHint(SDL_HINT_NO_SIGNAL_HANDLERS, "1");
    ok_ = SDL_InitSubSystem(SDL_INIT_GAMECONTROLLER) == 0;
  }
  ~PadSubsystem() {
    if (ok_) SDL_QuitSubSystem(SDL_INIT_GAMECONTROLLER);
  }
  bool ok() const { return ok_; }

 private:
  bool ok_{false};
};

// A virtual device; type GAMECONTROLLER gets SDL's own mapping (button i = controller button i).
class Virtual {
 public:
  Virtual(SDL_JoystickType type, int buttons, Uint16 vendor, Uint16 product) {
    SDL_VirtualJoystickDesc d;
    SDL_zero(d);
    d.version = SDL_VIRTUAL_JOYSTICK_DESC_VERSION;
    d.type = static_cast<Uint16>(type);
    d.naxes = 6;
    d.nbuttons = static_cast<Uint16>(buttons);
    d.vendor_id = vendor;
    d.product_id = product;
    d.name = "cohelm virtual pad";
    index_ = SDL_JoystickAttachVirtualEx(&d);
    js_ = index_ >= 0 ? SDL_JoystickOpen(index_) : nullptr;
  }
  ~Virtual() {
    if (pad_ != nullptr) SDL_GameControllerClose(pad_);
    if (js_ != nullptr) SDL_JoystickClose(js_);
    if (index_ >= 0) SDL_JoystickDetachVirtual(index_);
  }
  bool ok() const { return js_ != nullptr; }
  int index() const { return index_; }
  SDL_GameController* open_pad() { return pad_ = SDL_GameControllerOpen(index_); }
  void press(int raw_button, bool down) {
    SDL_JoystickSetVirtualButton(js_, raw_button, down ? 1 : 0);
    SDL_GameControllerUpdate();
  }

 private:
  int index_{-1};
  SDL_Joystick* js_{nullptr};
  SDL_GameController* pad_{nullptr};
};

std::uint32_t bit(PadButton b) { return 1u << static_cast<unsigned>(b); }

TEST(SdlPad, AKnownPadMapsWithoutConfigurationAndArmsWithTheChord) {
  PadSubsystem sdl;
  ASSERT_TRUE(sdl.ok()) << SDL_GetError();
  Virtual v(SDL_JOYSTICK_TYPE_GAMECONTROLLER, SDL_CONTROLLER_BUTTON_MAX, 0, 0);
  ASSERT_TRUE(v.ok()) << SDL_GetError();
  ASSERT_TRUE(SDL_IsGameController(v.index()));
  SDL_GameController* pad = v.open_pad();
  ASSERT_NE(pad, nullptr) << SDL_GetError();
  EXPECT_EQ(pad_buttons(pad), 0u);
  v.press(SDL_CONTROLLER_BUTTON_START, true);
  v.press(SDL_CONTROLLER_BUTTON_BACK, true);
  EXPECT_EQ(pad_buttons(pad), bit(PadButton::kStart) | bit(PadButton::kBack));

  ButtonLogic logic(ButtonParams{});
  double t = 0.0;
  for (int i = 0; i < 600; ++i) logic.step(t += 0.001, pad_buttons(pad));
  EXPECT_EQ(logic.outputs().arm_toggles, 1u) << "start + back held 0.6 s";
  v.press(SDL_CONTROLLER_BUTTON_START, false);
  v.press(SDL_CONTROLLER_BUTTON_BACK, false);
  v.press(SDL_CONTROLLER_BUTTON_X, true);
  for (int i = 0; i < 50; ++i) logic.step(t += 0.001, pad_buttons(pad));
  EXPECT_EQ(logic.outputs().markers, 1u);
  EXPECT_EQ(logic.outputs().arm_toggles, 1u);
  EXPECT_EQ(pad_buttons(nullptr), 0u);
}

TEST(SdlPad, AnUnknownPadMapsThroughAMappingFile) {
  PadSubsystem sdl;
  ASSERT_TRUE(sdl.ok()) << SDL_GetError();
  // A plain joystick with 4 buttons, wired: raw 0 = start, 1 = back, 2 = x, 3 = a. SDL takes
  // only the file's lines that name its platform.
  Virtual v(SDL_JOYSTICK_TYPE_UNKNOWN, 4, 0x1234, 0x5678);
  ASSERT_TRUE(v.ok()) << SDL_GetError();
  EXPECT_FALSE(SDL_IsGameController(v.index())) << "SDL does not know it";
  char guid[40];
  SDL_JoystickGetGUIDString(SDL_JoystickGetDeviceGUID(v.index()), guid, sizeof guid);
  const std::string file =
      (std::filesystem::temp_directory_path() / ("cohelm_pad_" + std::to_string(getpid()) + ".txt")).string();
  {
    std::ofstream f(file);
    f << "# cohelm test pad\n"
      << guid << ",cohelm test pad,start:b0,back:b1,x:b2,a:b3,leftx:a0,lefty:a1,platform:Linux,\n";
  }
  std::string why;
  EXPECT_EQ(load_pad_mappings(file, &why), 1) << why;
  std::filesystem::remove(file);
  ASSERT_TRUE(SDL_IsGameController(v.index()));
  SDL_GameController* pad = v.open_pad();
  ASSERT_NE(pad, nullptr) << SDL_GetError();
  v.press(0, true);
  EXPECT_EQ(pad_buttons(pad), bit(PadButton::kStart));
  v.press(0, false);
  v.press(3, true);
  EXPECT_EQ(pad_buttons(pad), bit(PadButton::kA));

  EXPECT_LT(load_pad_mappings("/nonexistent/mappings.txt", &why), 0);
  EXPECT_NE(why.find("/nonexistent/mappings.txt"), std::string::npos) << why;
}

}  // namespace
}  // namespace cohelm::haptic_console
