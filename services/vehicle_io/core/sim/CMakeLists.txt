# The simulator's dynamics core: pure, deterministic, no DDS.
cohelm_library(vehicle_io_sim_core
  SOURCES
    hydrodynamics.cpp
    current.cpp
    thrusters.cpp
  PUBLIC_LIBS cohelm_geometry
  PRIVATE_LIBS Eigen3::Eigen)
