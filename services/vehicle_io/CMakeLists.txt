add_subdirectory(core/sim)
add_subdirectory(core/render)
add_subdirectory(core/mavlink)

# The backends behind backend.hpp; `sim` needs both cores.
cohelm_library(vehicle_io_backends
  SOURCES sim_backend.cpp
  PUBLIC_LIBS vehicle_io_sim_core vehicle_io_render_core cohelm_scenario cohelm_geometry)
# The node as a library too: the trial runner loads vehicle_io.yaml through the same
# describe() so a lockstep study simulates the vehicle the live service simulates.
cohelm_library(vehicle_io_node SOURCES vehicle_io_node.cpp
  PUBLIC_LIBS vehicle_io_backends cohelm_runtime cohelm_dds cohelm_config)
cohelm_executable(vehicle_io SOURCES main.cpp LIBS vehicle_io_node)
