# recording.mcap read by npm's @mcap/core and Foxglove's omgidl decoder (tests/mcap).
cohelm_test(it_recorder_mcap SOURCES mcap_test.cpp LIBS cohelm_test_harness cohelm_dds DOMAIN 71 TIMEOUT 300)
set_property(TEST it_recorder_mcap APPEND PROPERTY ENVIRONMENT
  "COHELM_NODE=${COHELM_NODE}" "COHELM_NODE_MODULES=${COHELM_MCAP_NODE_MODULES}")
set_tests_properties(it_recorder_mcap PROPERTIES FIXTURES_REQUIRED mcap_npm)
# dds.ros2_names at the DDS level (ROS 2 itself is not installable here).
cohelm_test(it_ros2_names SOURCES ros2_names_test.cpp LIBS cohelm_test_harness cohelm_dds DOMAIN 72 TIMEOUT 180)
