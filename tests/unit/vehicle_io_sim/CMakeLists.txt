cohelm_test(unit_vehicle_io_sim
  SOURCES
    hydrodynamics_test.cpp
    current_test.cpp
    thrusters_test.cpp
    velocity_controller_test.cpp
    command_gate_test.cpp
    arm_requests_test.cpp
    sim_vehicle_test.cpp
    velocity_sensor_test.cpp
  LIBS vehicle_io_sim_core
  TIMEOUT 60)
