# haptic_console: the pure core now; the DDS node (sim and SDL devices, display) comes later.
add_subdirectory(core)
