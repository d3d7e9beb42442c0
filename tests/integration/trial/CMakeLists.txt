# The demo in its short form and the live-vs-lockstep consistency check: real processes.
add_test(NAME it_demo COMMAND /usr/bin/python3 -m unittest discover -v -s ${CMAKE_CURRENT_SOURCE_DIR} -p "test_*.py")
cohelm_claim_domain(it_demo 60 dom)
set_tests_properties(it_demo PROPERTIES TIMEOUT 480 RUN_SERIAL TRUE
  ENVIRONMENT "COHELM_SOURCE_DIR=${PROJECT_SOURCE_DIR};COHELM_BIN_DIR=${PROJECT_BINARY_DIR}/bin;${dom};CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml;MPLBACKEND=Agg;PYTHONPATH=${PROJECT_SOURCE_DIR}/tools/analysis")
