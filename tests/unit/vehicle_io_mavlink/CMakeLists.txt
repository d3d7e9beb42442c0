cohelm_test(unit_vehicle_io_mavlink SOURCES codec_test.cpp session_test.cpp
  LIBS vehicle_io_mavlink_core vehicle_io_sim_core TIMEOUT 60)
