cohelm_test(unit_haptic_console
  SOURCES
    maps_test.cpp
    haptic_loop_test.cpp
    operator_test.cpp
    population_test.cpp
    hud_test.cpp
    buttons_test.cpp
    guidance_map_test.cpp
    trial_setup_test.cpp
    pilot_actions_test.cpp
    hybrid_sleep_test.cpp
  LIBS haptic_console_core)

# The node's devices and loop (SDL through its virtual joystick, headless) and the display.
cohelm_test(unit_haptic_console_sdl SOURCES sdl_device_test.cpp sdl_pad_test.cpp LIBS haptic_console_node SDL2::SDL2)
cohelm_test(unit_haptic_console_display SOURCES display_test.cpp hud_display_test.cpp
  LIBS haptic_console_display opencv_imgproc opencv_imgcodecs)
