cohelm_test(unit_haptic_console
  SOURCES
    maps_test.cpp
    haptic_loop_test.cpp
    operator_test.cpp
    population_test.cpp
  LIBS haptic_console_core)
