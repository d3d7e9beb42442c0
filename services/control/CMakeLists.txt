# The control service. The core is pure (no DDS); the node comes in a later step.
cohelm_library(control_core
  SOURCES
    core/control_core.cpp
    core/control_params.cpp
    core/path_following_law.cpp
    core/stick_map.cpp
  PUBLIC_LIBS cohelm_geometry)
