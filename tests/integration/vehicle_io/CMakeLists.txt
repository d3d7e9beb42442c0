# vehicle_io over real DDS; domains 30-34 are this folder's.
if(TARGET vehicle_io)
  cohelm_test(it_vehicle_io_motion SOURCES motion_test.cpp
    LIBS cohelm_test_harness cohelm_dds cohelm_geometry DOMAIN 30 TIMEOUT 180)
  cohelm_test(it_vehicle_io_failsafe SOURCES failsafe_test.cpp
    LIBS cohelm_test_harness cohelm_dds DOMAIN 31 TIMEOUT 180)
  cohelm_test(it_vehicle_io_streams SOURCES streams_test.cpp
    LIBS cohelm_test_harness cohelm_dds cohelm_scenario cohelm_geometry opencv_core opencv_imgcodecs
    DOMAIN 32 TIMEOUT 180)
  cohelm_test(it_vehicle_io_arm SOURCES arm_test.cpp LIBS cohelm_test_harness cohelm_dds DOMAIN 33 TIMEOUT 120)
  add_dependencies(it_vehicle_io_arm haptic_console)
  # The tests start these binaries; building a test builds them too.
  foreach(t it_vehicle_io_motion it_vehicle_io_failsafe it_vehicle_io_streams it_vehicle_io_arm)
    add_dependencies(${t} vehicle_io cohelm-topic)
  endforeach()
endif()
