# The haptic_console node over real DDS: the console binary started by the harness, the
# test process as scripted publisher and subscriber. Domains 40-44 belong to these tests.
add_library(haptic_console_it_bus STATIC console_bus.cpp)
cohelm_warnings(haptic_console_it_bus)
target_include_directories(haptic_console_it_bus PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(haptic_console_it_bus PUBLIC cohelm_test_harness cohelm_dds)

cohelm_test(it_haptic_console_guidance SOURCES guidance_test.cpp LIBS haptic_console_it_bus DOMAIN 40 TIMEOUT 180)
# The tests start these binaries: building a test builds them.
add_dependencies(it_haptic_console_guidance haptic_console cohelm-topic)
