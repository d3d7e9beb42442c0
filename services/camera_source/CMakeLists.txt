# camera_source: the vehicle's H.264 RTP camera stream (BlueOS) -> camera/image and
# camera/status. The pure core, the node, and camera_decoder (its decoder process: OpenCV's
# GStreamer backend, which may block, in a process the node can kill).
add_subdirectory(core)
cohelm_executable(camera_source SOURCES main.cpp camera_source_node.cpp
  LIBS camera_source_core cohelm_runtime cohelm_dds cohelm_config opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d)
cohelm_executable(camera_decoder SOURCES decoder_main.cpp LIBS camera_source_core CLI11::CLI11 opencv_core opencv_videoio)
