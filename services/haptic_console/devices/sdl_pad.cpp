#include "services/haptic_console/devices/sdl_pad.hpp"

#include <SDL2/SDL.h>

#include "services/haptic_console/core/buttons.hpp"

namespace cohelm::haptic_console {

static_assert(static_cast<int>(PadButton::kCount) == SDL_CONTROLLER_BUTTON_MAX,
              "PadButton mirrors SDL_GameControllerButton");
static_assert(static_cast<int>(PadButton::kDpadUp) == SDL_CONTROLLER_BUTTON_DPAD_UP);
static_assert(static_cast<int>(PadButton::kTouchpad) == SDL_CONTROLLER_BUTTON_TOUCHPAD);

int load_pad_mappings(const std::string& path, std::string* why) {
  const int n = SDL_GameControllerAddMappingsFromFile(path.c_str());
  if (n < 0 && why != nullptr) *why = "SDL mapping file '" + path + "': " + SDL_GetError();
  return n;
}

std::uint32_t pad_buttons(SDL_GameController* pad) {
  if (pad == nullptr) return 0;
  std::uint32_t m = 0;
  for (int b = 0; b < SDL_CONTROLLER_BUTTON_MAX; ++b)
    if (SDL_GameControllerGetButton(pad, static_cast<SDL_GameControllerButton>(b)) != 0) m |= 1u << b;
  return m;
}

}  // namespace cohelm::haptic_console
