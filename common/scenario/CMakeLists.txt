# Scenario files (deploy/scenarios/*.yaml) -> validated cohelm::scenario::Scenario.
cohelm_library(cohelm_scenario
  SOURCES scenario.cpp parse.cpp
  PUBLIC_LIBS cohelm_geometry yaml-cpp
  PRIVATE_LIBS cohelm_config)
