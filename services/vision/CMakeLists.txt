# vision: camera frames -> path observation. Only the pure core exists so far; the DDS
# node (vision executable) links vision_core.
cohelm_library(vision_core
  SOURCES
    core/frame_decoder.cpp
    core/tape_detector.cpp
    core/tag_detector.cpp
    core/vision_pipeline.cpp
  PUBLIC_LIBS cohelm_geometry opencv_core opencv_imgproc
  PRIVATE_LIBS opencv_imgcodecs PkgConfig::APRILTAG)
