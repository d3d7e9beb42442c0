# The control service: the pure core (control_core, no DDS) and the node around it.
cohelm_library(control_core
  SOURCES
    core/control_core.cpp
    core/control_params.cpp
    core/path_following_law.cpp
    core/stick_map.cpp
  PUBLIC_LIBS cohelm_geometry cohelm_stickmap)
# The node as a library too: the trial runner loads control.yaml through the same describe()
# so a lockstep study runs with the parameters the live service uses.
cohelm_library(control_node SOURCES control_node.cpp PUBLIC_LIBS control_core cohelm_runtime cohelm_dds)
cohelm_executable(control SOURCES main.cpp LIBS control_node)
