# The field harness's probe: arrival times of cohelm topics on one side of a shaped tether.
cohelm_executable(tether_probe SOURCES tether_probe.cpp
  LIBS cohelm_dds cohelm_runtime CLI11::CLI11 nlohmann_json::nlohmann_json)
