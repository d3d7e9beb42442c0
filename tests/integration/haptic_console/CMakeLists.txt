# The haptic_console node over real DDS: the console binary started by the harness, the
# test process as scripted publisher and subscriber. Domains 40-45 belong to these tests (43: it_haptic_console_fullscreen, 44: it_haptic_console_loop_thread).
add_library(haptic_console_it_bus STATIC console_bus.cpp)
cohelm_warnings(haptic_console_it_bus)
target_include_directories(haptic_console_it_bus PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(haptic_console_it_bus PUBLIC cohelm_test_harness cohelm_dds)

cohelm_test(it_haptic_console_guidance SOURCES guidance_test.cpp LIBS haptic_console_it_bus DOMAIN 40 TIMEOUT 180)
# The tests start these binaries: building a test builds them.
add_dependencies(it_haptic_console_guidance haptic_console cohelm-topic)
cohelm_test(it_haptic_console_operator SOURCES operator_test.cpp LIBS haptic_console_it_bus haptic_console_node
  DOMAIN 41 TIMEOUT 180)
add_dependencies(it_haptic_console_operator haptic_console)
cohelm_test(it_haptic_console_display SOURCES display_test.cpp
  LIBS haptic_console_it_bus haptic_console_display opencv_imgproc opencv_imgcodecs DOMAIN 42 TIMEOUT 180)
add_dependencies(it_haptic_console_display haptic_console)
cohelm_test(it_haptic_console_hud SOURCES hud_test.cpp
  LIBS haptic_console_it_bus haptic_console_display opencv_imgproc opencv_imgcodecs DOMAIN 45 TIMEOUT 180)
add_dependencies(it_haptic_console_hud haptic_console recorder)
cohelm_test(it_haptic_console_fullscreen SOURCES fullscreen_test.cpp
  LIBS haptic_console_it_bus haptic_console_display opencv_imgproc opencv_imgcodecs DOMAIN 43 TIMEOUT 120)
add_dependencies(it_haptic_console_fullscreen haptic_console)
# The loop thread's set-up read back from /proc, and the bench's floor (bare_sleeper).
cohelm_test(it_haptic_console_loop_thread SOURCES loop_thread_test.cpp
  LIBS haptic_console_it_bus haptic_console_display opencv_imgproc opencv_imgcodecs DOMAIN 44 TIMEOUT 120)
add_dependencies(it_haptic_console_loop_thread haptic_console bare_sleeper)
