# The surface's joystick for haptic_console --device sdl: the input devices passed into the
# container (SDL2 opens /dev/input/event*; the container user needs the host's `input` group).
# Not tested here (no joystick on this machine).
services:
  haptic_console:
    devices:
      - /dev/input:/dev/input
    group_add:
      - input
