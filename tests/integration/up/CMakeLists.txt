# ./cohelm up as a user runs it: the default services start, Ctrl-C (SIGINT to the script)
# stops each with SIGTERM and a clean exit, nothing is left running. Domain 65 is this test's.
add_test(NAME it_up COMMAND /usr/bin/python3 -m unittest discover -v -s ${CMAKE_CURRENT_SOURCE_DIR} -p "test_*.py")
set_tests_properties(it_up PROPERTIES TIMEOUT 240
  ENVIRONMENT "COHELM_SOURCE_DIR=${PROJECT_SOURCE_DIR};COHELM_BUILD_DIR=${PROJECT_BINARY_DIR};COHELM_DOMAIN=65")
