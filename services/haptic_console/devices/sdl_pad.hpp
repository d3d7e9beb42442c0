// The gamepad's buttons through SDL's GameController API: SDL maps common pads (Xbox,
// PlayStation, Switch, many others) to one layout by its built-in database, so a button is
// named the same on all of them ("a", "start", "leftshoulder", core/buttons.hpp); a pad SDL
// does not know gets a line in a mapping file (SDL_GameControllerAddMappingsFromFile; the
// format of SDL's gamecontrollerdb.txt). The pressed set feeds ButtonLogic.
// Call from the thread that owns SDL (sdl_device.hpp).
#pragma once

#include <cstdint>
#include <string>

struct _SDL_GameController;

namespace cohelm::haptic_console {

/// Loads SDL mappings from `path` (needs SDL_INIT_GAMECONTROLLER). Returns the number of
/// mappings added; < 0 with `why` when the file cannot be read or parsed.
int load_pad_mappings(const std::string& path, std::string* why);

/// The pressed set of an open GameController, bit i = SDL_GameControllerButton i (= PadButton i).
std::uint32_t pad_buttons(_SDL_GameController* pad);

}  // namespace cohelm::haptic_console
