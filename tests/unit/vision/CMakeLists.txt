# Vision core tests. The painted-frame tests need nothing but the core; the accuracy
# and golden tests render deploy/scenarios/u_path.yaml with the simulator's renderer.
cohelm_test(unit_vision
  SOURCES
    synthetic_scene.cpp
    decode_test.cpp
    tape_test.cpp
    colour_mask_test.cpp
    pipeline_test.cpp
    upath_accuracy_test.cpp
    golden_test.cpp
  LIBS vision_core vehicle_io_render_core cohelm_scenario opencv_imgcodecs PkgConfig::APRILTAG
    nlohmann_json::nlohmann_json)
target_compile_definitions(unit_vision PRIVATE COHELM_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Refreshes tests/data/vision (not a test): vision_golden_gen <repo>/tests/data/vision
cohelm_executable(vision_golden_gen SOURCES golden_gen.cpp
  LIBS vision_core vehicle_io_render_core cohelm_scenario opencv_imgcodecs nlohmann_json::nlohmann_json)
