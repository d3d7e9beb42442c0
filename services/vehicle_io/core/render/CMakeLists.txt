# The simulator's camera: scenario surface -> seeded upward camera frames, JPEG encoding.
cohelm_library(vehicle_io_render_core
  SOURCES renderer.cpp
  PUBLIC_LIBS cohelm_scenario cohelm_geometry opencv_core opencv_imgproc
  PRIVATE_LIBS opencv_imgcodecs PkgConfig::APRILTAG)
