cohelm_library(cohelm_geometry SOURCES path.cpp camera.cpp)
