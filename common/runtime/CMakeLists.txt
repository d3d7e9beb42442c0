cohelm_library(cohelm_runtime SOURCES runtime.cpp loop_timing.cpp
  PUBLIC_LIBS cohelm_config cohelm_dds spdlog::spdlog CLI11::CLI11 Threads::Threads)
