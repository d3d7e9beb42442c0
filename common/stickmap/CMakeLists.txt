cohelm_library(cohelm_stickmap SOURCES stick_map.cpp guidance_range.cpp stick_map_check.cpp)
# stick_map.* keys (one key set for control and haptic_console).
cohelm_library(cohelm_stickmap_config SOURCES stick_map_config.cpp PUBLIC_LIBS cohelm_stickmap PRIVATE_LIBS cohelm_config)
