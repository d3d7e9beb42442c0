# camera_source's pure core: calibration, RTP inspection, the decoder's frame pipe and the
# stream's state. No DDS, no clock, no sockets.
cohelm_library(camera_source_core
  SOURCES calibration.cpp rtp.cpp frame_pipe.cpp stream_monitor.cpp
  PUBLIC_LIBS cohelm_geometry
  PRIVATE_LIBS yaml-cpp)
