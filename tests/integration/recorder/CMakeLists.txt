# recording.mcap read by npm's @mcap/core and Foxglove's omgidl decoder (tests/mcap).
cohelm_test(it_recorder_mcap SOURCES mcap_test.cpp LIBS cohelm_test_harness cohelm_dds DOMAIN 71 TIMEOUT 300)
set_property(TEST it_recorder_mcap APPEND PROPERTY ENVIRONMENT
  "COHELM_NODE=${COHELM_NODE}" "COHELM_NODE_MODULES=${COHELM_MCAP_NODE_MODULES}")
set_tests_properties(it_recorder_mcap PROPERTIES FIXTURES_REQUIRED mcap_npm)
