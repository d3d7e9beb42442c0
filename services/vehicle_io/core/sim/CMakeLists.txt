# The simulator's dynamics core: pure, deterministic, no DDS.
cohelm_library(vehicle_io_sim_core
  SOURCES
    hydrodynamics.cpp
    current.cpp
    thrusters.cpp
    velocity_controller.cpp
    command_gate.cpp
    arm_requests.cpp
    velocity_sensor.cpp
    sim_vehicle.cpp
  PUBLIC_LIBS cohelm_geometry
  PRIVATE_LIBS Eigen3::Eigen)
