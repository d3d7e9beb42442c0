cohelm_test(unit_camera_source SOURCES calibration_test.cpp rtp_test.cpp stream_monitor_test.cpp
  LIBS camera_source_core TIMEOUT 60)
