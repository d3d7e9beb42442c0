add_test(NAME unit_deploy COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR} -p "test_*.py" -v)
set_tests_properties(unit_deploy PROPERTIES TIMEOUT 60
  ENVIRONMENT "COHELM_SOURCE_DIR=${PROJECT_SOURCE_DIR};COHELM_BIN_DIR=${PROJECT_BINARY_DIR}/bin")
