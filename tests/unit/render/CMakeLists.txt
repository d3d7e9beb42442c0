cohelm_test(unit_render SOURCES render_test.cpp
  LIBS vehicle_io_render_core cohelm_scenario opencv_imgcodecs PkgConfig::APRILTAG)
# The tests render deploy/scenarios/*.yaml from the source tree.
target_compile_definitions(unit_render PRIVATE COHELM_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
