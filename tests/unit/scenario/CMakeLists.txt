cohelm_test(unit_scenario SOURCES scenario_test.cpp LIBS cohelm_scenario)
# The tests read deploy/scenarios and tests/data/scenarios from the source tree.
target_compile_definitions(unit_scenario PRIVATE COHELM_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
