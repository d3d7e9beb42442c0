cohelm_test(unit_geometry SOURCES geometry_test.cpp LIBS cohelm_geometry)
cohelm_test(unit_stickmap SOURCES stickmap_test.cpp LIBS cohelm_stickmap)
foreach(area config dds control camera_source vehicle_io_sim vehicle_io_video vehicle_io_mavlink scenario render vision haptic_console trial recorder analysis deploy)
  add_subdirectory(${area})
endforeach()

# The format check always exists: without clang-format it fails and says what to install
# (a missing tool must not silently drop a test).
find_program(COHELM_CLANG_FORMAT clang-format)
add_test(NAME format_check COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/format_check.sh)
