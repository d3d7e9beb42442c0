# The field harness's probe: arrival times of cohelm topics on one side of a shaped tether.
cohelm_executable(tether_probe SOURCES tether_probe.cpp
  LIBS cohelm_dds cohelm_runtime CLI11::CLI11 nlohmann_json::nlohmann_json)
# The harness as a test: one CC trial at 3 Mbit/s with a 3 s cut, in its own namespaces (so
# no domain clash with the other tests); needs root and ip netns, else it is skipped saying why.
add_test(NAME field_tether COMMAND /usr/bin/python3 -m unittest -v test_tether
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(field_tether PROPERTIES TIMEOUT 400 RUN_SERIAL TRUE
  ENVIRONMENT "COHELM_SOURCE_DIR=${PROJECT_SOURCE_DIR};COHELM_BIN_DIR=${PROJECT_BINARY_DIR}/bin")
