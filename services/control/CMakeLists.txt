# The control service: the pure core (control_core, no DDS), its configuration and the node.
cohelm_library(control_core
  SOURCES
    core/control_core.cpp
    core/control_params.cpp
    core/path_following_law.cpp
    core/stick_map.cpp
  PUBLIC_LIBS cohelm_geometry cohelm_stickmap)
# Config, describe() and the mapping to ControlParams, without DDS: the node and the trial
# runner (which loads control.yaml the same way, so a lockstep study runs with the
# parameters the live service uses) link it.
cohelm_library(control_config SOURCES control_config.cpp
  PUBLIC_LIBS control_core cohelm_config cohelm_dds_config cohelm_stickmap_config)
cohelm_library(control_node SOURCES control_node.cpp PUBLIC_LIBS control_config cohelm_runtime cohelm_dds)
cohelm_executable(control SOURCES main.cpp LIBS control_node)
