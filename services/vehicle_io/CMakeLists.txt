add_subdirectory(core/sim)
add_subdirectory(core/mavlink)
add_subdirectory(core/render)
add_subdirectory(core/video)
add_subdirectory(core/ardusub_sim)

# The backends behind backend.hpp: `sim` needs the sim and render cores, `mavlink` the
# MAVLink core.
cohelm_library(vehicle_io_backends
  SOURCES sim_backend.cpp mavlink_backend.cpp
  PUBLIC_LIBS vehicle_io_sim_core vehicle_io_render_core vehicle_io_mavlink_core cohelm_scenario cohelm_geometry spdlog::spdlog)
# Config, describe(), the rules between keys and the backends' parameters, without DDS: the
# node and the trial runner (which loads vehicle_io.yaml the same way, so a lockstep study
# simulates the vehicle the live service simulates) link it.
cohelm_library(vehicle_io_config SOURCES vehicle_io_config.cpp
  PUBLIC_LIBS vehicle_io_backends vehicle_io_video_core cohelm_config cohelm_dds_config)
cohelm_library(vehicle_io_node SOURCES vehicle_io_node.cpp
  PUBLIC_LIBS vehicle_io_config cohelm_runtime cohelm_dds)
cohelm_executable(vehicle_io SOURCES main.cpp LIBS vehicle_io_node)
# The ArduSub stand-in: the simulator behind MAVLink on UDP (tests and the mavlink demo).
# With --scenario it renders its camera and streams it as H.264 RTP (ardusub_sim_video) and,
# with --bus, publishes sim/truth and takes trial resets over DDS (ardusub_sim_bus).
cohelm_executable(ardusub_sim SOURCES ardusub_sim_main.cpp ardusub_sim_video.cpp ardusub_sim_bus.cpp
  LIBS vehicle_io_ardusub_sim_core vehicle_io_render_core cohelm_scenario cohelm_dds CLI11::CLI11 opencv_videoio)
