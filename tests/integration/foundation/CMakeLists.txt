# Each integration test has its own DDS domain id so that ctest -j runs them side by side.
cohelm_test(it_topic_roundtrip SOURCES topic_roundtrip_test.cpp LIBS cohelm_test_harness cohelm_dds DOMAIN 11 TIMEOUT 180)
cohelm_test(it_qos_events SOURCES qos_events_test.cpp LIBS cohelm_test_harness cohelm_dds DOMAIN 12 TIMEOUT 120)
cohelm_test(it_service_config SOURCES service_config_test.cpp LIBS cohelm_test_harness yaml-cpp DOMAIN 13 TIMEOUT 120)
cohelm_test(it_recorder SOURCES recorder_test.cpp LIBS cohelm_test_harness cohelm_dds DOMAIN 14 TIMEOUT 120)
