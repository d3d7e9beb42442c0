# The control service: the pure core (control_core, no DDS) and the node around it.
cohelm_library(control_core
  SOURCES
    core/control_core.cpp
    core/control_params.cpp
    core/path_following_law.cpp
    core/stick_map.cpp
  PUBLIC_LIBS cohelm_geometry)
cohelm_executable(control SOURCES main.cpp control_node.cpp LIBS control_core cohelm_runtime cohelm_dds)
