# ./cohelm experiment --conditions on a 2-condition grid (issue 15): the real trial binary in
# lockstep, the statistics, the report and the figure.
add_test(NAME it_conditions COMMAND /usr/bin/python3 -m unittest discover -v -s ${CMAKE_CURRENT_SOURCE_DIR} -p "test_*.py")
set_tests_properties(it_conditions PROPERTIES TIMEOUT 600
  ENVIRONMENT "COHELM_SOURCE_DIR=${PROJECT_SOURCE_DIR};COHELM_BUILD_DIR=${PROJECT_BINARY_DIR};MPLBACKEND=Agg")
