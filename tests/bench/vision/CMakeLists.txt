# bench_vision: a plain main() printing per-stage figures (not a test).
cohelm_executable(bench_vision SOURCES bench_vision.cpp
  LIBS vision_core vehicle_io_render_core cohelm_scenario opencv_imgcodecs PkgConfig::APRILTAG)
