cohelm_test(unit_control
  SOURCES
    closed_loop_test.cpp
    control_core_test.cpp
    law_test.cpp
    stick_map_test.cpp
  LIBS control_core cohelm_geometry)
