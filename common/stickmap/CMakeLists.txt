cohelm_library(cohelm_stickmap SOURCES stick_map.cpp guidance_range.cpp)
