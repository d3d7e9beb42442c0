# DDS Security with real processes over real DDS on loopback (the material is made by
# tools/security.sh in each test); domains 91-94 are this folder's.
if(TARGET vehicle_io)
  cohelm_test(it_security_access SOURCES access_test.cpp LIBS cohelm_test_harness cohelm_dds DOMAIN 91 TIMEOUT 240)
  cohelm_test(it_security_attacks SOURCES attacks_test.cpp LIBS cohelm_test_harness cohelm_dds DOMAIN 92 TIMEOUT 240)
  foreach(t it_security_access it_security_attacks)
    add_dependencies(${t} vehicle_io vision control cohelm-topic)
  endforeach()
endif()
# Captures loopback with tcpdump (root or CAP_NET_RAW); domains 93 (secured) and 94 (plain).
if(TARGET vehicle_io)
  cohelm_test(it_security_capture SOURCES capture_test.cpp LIBS cohelm_test_harness cohelm_dds DOMAIN 93 TIMEOUT 240)
  cohelm_claim_domain(it_security_capture 94 plain COHELM_PLAIN_DOMAIN)
  set_property(TEST it_security_capture APPEND PROPERTY ENVIRONMENT "${plain}")
  add_dependencies(it_security_capture vehicle_io cohelm-topic)
endif()
# ./cohelm demo --secure, one CC trial (domain 95).
add_test(NAME it_security_demo COMMAND /usr/bin/python3 -m unittest -v test_secure_demo
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
cohelm_claim_domain(it_security_demo 95 dom)
set_tests_properties(it_security_demo PROPERTIES TIMEOUT 360
  ENVIRONMENT "COHELM_SOURCE_DIR=${PROJECT_SOURCE_DIR};COHELM_BIN_DIR=${PROJECT_BINARY_DIR}/bin;${dom};CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml;MPLBACKEND=Agg;PYTHONPATH=${PROJECT_SOURCE_DIR}/tools/analysis")
