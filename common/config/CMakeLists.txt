cohelm_library(cohelm_config SOURCES config.cpp PRIVATE_LIBS yaml-cpp)
