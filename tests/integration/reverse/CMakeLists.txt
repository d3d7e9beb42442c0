# Issue 15, reversing live: the demo's services over DDS drive s_curve_reverse (MC then CC).
add_test(NAME it_demo_reverse COMMAND /usr/bin/python3 -m unittest -v test_reverse_demo
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
cohelm_claim_domain(it_demo_reverse 61 dom)
set_tests_properties(it_demo_reverse PROPERTIES TIMEOUT 480 RUN_SERIAL TRUE
  ENVIRONMENT "COHELM_SOURCE_DIR=${PROJECT_SOURCE_DIR};COHELM_BIN_DIR=${PROJECT_BINARY_DIR}/bin;${dom};CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml;MPLBACKEND=Agg;PYTHONPATH=${PROJECT_SOURCE_DIR}/tools/analysis")
