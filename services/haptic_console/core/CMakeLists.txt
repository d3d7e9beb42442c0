# The pure core of the haptic console: stick model, haptic controller, stick maps, the
# simulated operator and its population, a trial's participant and world. No DDS, no
# logging, no clock.
cohelm_library(haptic_console_core
  SOURCES
    yaw_map.cpp
    speed_map.cpp
    stick_model.cpp
    haptic_controller.cpp
    console.cpp
    arm.cpp
    sim_operator.cpp
    population.cpp
    hud.cpp
    buttons.cpp
    pilot_actions.cpp
    trial_setup.cpp
    guidance_map.cpp
  PUBLIC_LIBS cohelm_geometry cohelm_stickmap
  PRIVATE_LIBS fmt::fmt)
