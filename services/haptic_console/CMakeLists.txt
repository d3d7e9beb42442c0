# haptic_console: the pure core (core/), the devices, the display and the DDS node.
add_subdirectory(core)

# Devices behind the 1 kHz loop: the simulated stick + operator, and SDL2 joysticks.
cohelm_library(haptic_console_devices
  SOURCES devices/sim_device.cpp devices/sdl_device.cpp devices/sdl_pad.cpp
  PUBLIC_LIBS haptic_console_core Threads::Threads
  PRIVATE_LIBS SDL2::SDL2)

# The operator display (OpenCV HighGUI window on its own thread).
cohelm_library(haptic_console_display
  SOURCES display.cpp
  PUBLIC_LIBS haptic_console_core cohelm_geometry opencv_core Threads::Threads
  PRIVATE_LIBS opencv_imgproc opencv_imgcodecs opencv_highgui fmt::fmt)

# Config, describe(), validate() and the core's parameters, without DDS, SDL or HighGUI
# (the device and display parameter structs come from their headers; opencv_core for
# display.hpp's types): the node and the trial runner link it.
cohelm_library(haptic_console_config
  SOURCES haptic_console_config.cpp
  PUBLIC_LIBS haptic_console_core cohelm_config cohelm_dds_config cohelm_stickmap_config cohelm_geometry opencv_core)

# The loop thread's preparation and hybrid sleep (the node's loop and the bench's bare
# sleeper share it): no DDS.
cohelm_library(haptic_console_loop_thread
  SOURCES loop_thread.cpp
  PUBLIC_LIBS haptic_console_core cohelm_runtime
  PRIVATE_LIBS fmt::fmt)

# The node: threads, DDS I/O.
cohelm_library(haptic_console_node
  SOURCES console_node.cpp console_loop.cpp console_log.cpp peer_watch.cpp guidance_gate.cpp trial_follower.cpp
  PUBLIC_LIBS haptic_console_loop_thread haptic_console_config haptic_console_devices haptic_console_display cohelm_runtime cohelm_dds)

cohelm_executable(haptic_console SOURCES main.cpp LIBS haptic_console_node)
