#!/usr/bin/env bash
# The trial service (a batch runner) links the other services' config libraries, not their
# nodes: no SDL2, no OpenCV HighGUI. The console, which does open a joystick and a window,
# is checked to link both, so the test cannot pass for a pattern that never matches.
#   links_no_ui.sh TRIAL_BINARY CONSOLE_BINARY
set -euo pipefail
ui='libSDL2|libopencv_highgui'
trial_libs="$(ldd "$1")"
console_libs="$(ldd "$2")"
if grep -E "$ui" <<<"$trial_libs"; then
  echo "FAIL: $1 links SDL2 or HighGUI (above)"
  exit 1
fi
grep -q 'libSDL2' <<<"$console_libs" || { echo "FAIL: $2 does not link SDL2: the check is broken"; exit 1; }
grep -q 'libopencv_highgui' <<<"$console_libs" || { echo "FAIL: $2 does not link HighGUI: the check is broken"; exit 1; }
echo "ok: $(basename "$1") links neither SDL2 nor HighGUI; $(basename "$2") links both"
