# ./cohelm up as a user runs it: the default services start, Ctrl-C (SIGINT to the script)
# stops each with SIGTERM and a clean exit, nothing is left running. Domains 65 (up) and 66 (the
# tether configurations) are this test's.
add_test(NAME it_up COMMAND /usr/bin/python3 -m unittest discover -v -s ${CMAKE_CURRENT_SOURCE_DIR} -p "test_*.py")
cohelm_claim_domain(it_up 65 dom)
cohelm_claim_domain(it_up 66 dom_tether COHELM_TETHER_TEST_DOMAIN)
set_tests_properties(it_up PROPERTIES TIMEOUT 240
  ENVIRONMENT "COHELM_SOURCE_DIR=${PROJECT_SOURCE_DIR};COHELM_BUILD_DIR=${PROJECT_BINARY_DIR};${dom};${dom_tether}")
