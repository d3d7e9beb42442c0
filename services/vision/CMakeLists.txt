# vision: camera frames -> path observation. The pure core (vision_core, no DDS) and the
# node around it (vision executable, vision_node.hpp).
cohelm_library(vision_core
  SOURCES
    core/colour_mask.cpp
    core/frame_decoder.cpp
    core/tape_detector.cpp
    core/tag_detector.cpp
    core/vision_pipeline.cpp
  PUBLIC_LIBS cohelm_geometry opencv_core opencv_imgproc
  PRIVATE_LIBS opencv_imgcodecs PkgConfig::APRILTAG)
cohelm_executable(vision SOURCES main.cpp vision_node.cpp LIBS vision_core cohelm_runtime cohelm_dds cohelm_config)
