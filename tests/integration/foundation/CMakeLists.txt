# Each integration test has its own DDS domain id so that ctest -j runs them side by side.
cohelm_test(it_topic_roundtrip SOURCES topic_roundtrip_test.cpp LIBS cohelm_test_harness cohelm_dds DOMAIN 11 TIMEOUT 180)
cohelm_test(it_qos_events SOURCES qos_events_test.cpp LIBS cohelm_test_harness cohelm_dds DOMAIN 12 TIMEOUT 120)
