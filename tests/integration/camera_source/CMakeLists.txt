# camera_source with the real processes on loopback: the stand-in's H.264 RTP stream to
# vision (domain 35, UDP 25350-25359) and the stream's failures (domain 36, UDP 25360-25369).
if(TARGET camera_source AND TARGET ardusub_sim)
  set(env "PYTHONDONTWRITEBYTECODE=1;COHELM_SOURCE_DIR=${PROJECT_SOURCE_DIR};COHELM_BIN_DIR=${PROJECT_BINARY_DIR}/bin;CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")
  add_test(NAME it_camera_source_stream
    COMMAND /usr/bin/python3 -m unittest -v test_stream WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  cohelm_claim_domain(it_camera_source_stream 35 dom)
  set_tests_properties(it_camera_source_stream PROPERTIES TIMEOUT 180 ENVIRONMENT "${env};${dom}")
  add_test(NAME it_camera_source_failures
    COMMAND /usr/bin/python3 -m unittest -v test_failures WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  cohelm_claim_domain(it_camera_source_failures 36 dom)
  set_tests_properties(it_camera_source_failures PROPERTIES TIMEOUT 240 ENVIRONMENT "${env};${dom}")
endif()

# ./cohelm demo --backend mavlink in its short form (s_curve, MC then CC): vehicle_io flies
# the stand-in over MAVLink, vision sees its H.264 stream; CC must beat MC. Domain 37 (the
# demo derives its UDP ports from it: MAVLink 14637, video 5737).
if(TARGET camera_source AND TARGET ardusub_sim AND TARGET trial)
  add_test(NAME it_demo_mavlink
    COMMAND /usr/bin/python3 -m unittest -v test_demo_mavlink WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  cohelm_claim_domain(it_demo_mavlink 37 dom)
  set_tests_properties(it_demo_mavlink PROPERTIES TIMEOUT 480 RUN_SERIAL TRUE
    ENVIRONMENT "${env};${dom};MPLBACKEND=Agg;PYTHONPATH=${PROJECT_SOURCE_DIR}/tools/analysis")
endif()
