cohelm_test(unit_config SOURCES config_test.cpp LIBS cohelm_config cohelm_dds yaml-cpp)
target_compile_definitions(unit_config PRIVATE COHELM_SOURCE_DIR_FOR_TESTS="${PROJECT_SOURCE_DIR}")

# The services' config libraries on their own (no DDS, SDL or HighGUI linked): ranges
# declared once in describe(), the rules between keys reported with the key.
cohelm_test(unit_service_config SOURCES service_config_libs_test.cpp
  LIBS control_config vehicle_io_config haptic_console_config)
target_compile_definitions(unit_service_config PRIVATE COHELM_SOURCE_DIR_FOR_TESTS="${PROJECT_SOURCE_DIR}")
add_test(NAME unit_trial_links_no_ui
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/links_no_ui.sh $<TARGET_FILE:trial> $<TARGET_FILE:haptic_console>)
cohelm_test(unit_loop_timing SOURCES loop_timing_test.cpp LIBS cohelm_runtime)
