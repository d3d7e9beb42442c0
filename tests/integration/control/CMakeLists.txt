# The control node over real DDS: the control binary started by the harness, the test
# process as scripted publisher and subscriber. Domains 20-25 belong to these tests.
add_library(control_it_bus STATIC control_bus.cpp)
cohelm_warnings(control_it_bus)
target_include_directories(control_it_bus PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(control_it_bus PUBLIC cohelm_test_harness cohelm_dds)

cohelm_test(it_control_deadman SOURCES deadman_test.cpp LIBS control_it_bus DOMAIN 20 TIMEOUT 180)
cohelm_test(it_control_assist SOURCES assist_test.cpp LIBS control_it_bus control_core DOMAIN 21 TIMEOUT 180)
cohelm_test(it_control_inputs SOURCES inputs_test.cpp LIBS control_it_bus DOMAIN 22 TIMEOUT 180)
# The tests start these binaries: building a test builds them.
add_dependencies(it_control_deadman control cohelm-topic)
add_dependencies(it_control_assist control)
add_dependencies(it_control_inputs control)
cohelm_test(it_control_latency SOURCES latency_test.cpp LIBS control_it_bus DOMAIN 23 TIMEOUT 180)
add_dependencies(it_control_latency control)
# The stick-map cross-check with the real control and haptic_console processes (issue 16).
cohelm_test(it_control_stick_map SOURCES stick_map_test.cpp LIBS control_it_bus DOMAIN 25 TIMEOUT 240)
add_dependencies(it_control_stick_map control haptic_console)
