# The field harness's probe: arrival times of cohelm topics on one side of a shaped tether.
cohelm_executable(tether_probe SOURCES tether_probe.cpp
  LIBS cohelm_dds cohelm_runtime CLI11::CLI11 nlohmann_json::nlohmann_json)
# The harness as tests, in their own namespaces (so no domain clash with the other tests):
# the trials at every rate, cut and loss (about 6 trials of 40-50 s), and the chaos test.
# They need root and ip netns, else they are skipped saying why.
add_test(NAME field_tether COMMAND /usr/bin/python3 -m unittest -v test_tether
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME field_chaos COMMAND /usr/bin/python3 -m unittest -v test_chaos
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(field_tether PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE
  ENVIRONMENT "COHELM_SOURCE_DIR=${PROJECT_SOURCE_DIR};COHELM_BIN_DIR=${PROJECT_BINARY_DIR}/bin")
set_tests_properties(field_chaos PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE
  ENVIRONMENT "COHELM_SOURCE_DIR=${PROJECT_SOURCE_DIR};COHELM_BIN_DIR=${PROJECT_BINARY_DIR}/bin")
