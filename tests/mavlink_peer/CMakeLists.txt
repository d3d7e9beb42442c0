# Checks against npm's node-mavlink, an independent MAVLink implementation. The fixture
# installs the pinned package (package-lock.json) into the build tree once; after that the
# tests run offline. node and npm come from Debian (deploy/debian-packages.txt).
add_executable(mavlink_golden mavlink_golden.cpp)
cohelm_warnings(mavlink_golden)
target_link_libraries(mavlink_golden PRIVATE vehicle_io_mavlink_core nlohmann_json::nlohmann_json)
set_target_properties(mavlink_golden PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)

set(COHELM_NPM_DIR ${PROJECT_BINARY_DIR}/tests/mavlink_peer)
add_test(NAME mavlink_peer_npm_setup COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/npm_setup.sh ${COHELM_NPM_DIR})
set_tests_properties(mavlink_peer_npm_setup PROPERTIES FIXTURES_SETUP mavlink_peer TIMEOUT 300)

find_program(COHELM_NODE NAMES node nodejs)
if(NOT COHELM_NODE)
  set(COHELM_NODE node)  # the test then fails, saying node is missing
endif()
add_test(NAME mavlink_golden_node COMMAND ${COHELM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/golden.js
  ${PROJECT_BINARY_DIR}/tests/mavlink_golden)
set_tests_properties(mavlink_golden_node PROPERTIES FIXTURES_REQUIRED mavlink_peer TIMEOUT 120
  ENVIRONMENT "NODE_PATH=${COHELM_NPM_DIR}/node_modules")

# vehicle_io --backend mavlink against a node-mavlink fake ArduSub over UDP and DDS.
# Domains 77-79 and UDP ports 24770-24799 are this folder's.
if(TARGET vehicle_io)
  add_test(NAME it_vehicle_io_mavlink_fake_ardusub
    COMMAND ${COHELM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/fake_ardusub.js ${PROJECT_BINARY_DIR}/bin 24770)
  cohelm_claim_domain(it_vehicle_io_mavlink_fake_ardusub 77 dom)
  set_tests_properties(it_vehicle_io_mavlink_fake_ardusub PROPERTIES FIXTURES_REQUIRED mavlink_peer TIMEOUT 180
    ENVIRONMENT "NODE_PATH=${COHELM_NPM_DIR}/node_modules;${dom};CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")
endif()

# The ArduSub stand-in against a node-mavlink GCS client, and vehicle_io flying it.
if(TARGET ardusub_sim AND TARGET vehicle_io)
  add_test(NAME it_ardusub_sim_node_client
    COMMAND ${COHELM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/standin_client.js ${PROJECT_BINARY_DIR}/bin 24775)
  set_tests_properties(it_ardusub_sim_node_client PROPERTIES FIXTURES_REQUIRED mavlink_peer TIMEOUT 120
    ENVIRONMENT "NODE_PATH=${COHELM_NPM_DIR}/node_modules")
  add_test(NAME it_vehicle_io_mavlink_standin
    COMMAND ${COHELM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/standin_vehicle_io.js ${PROJECT_BINARY_DIR}/bin 24780)
  cohelm_claim_domain(it_vehicle_io_mavlink_standin 78 dom)
  set_tests_properties(it_vehicle_io_mavlink_standin PROPERTIES FIXTURES_REQUIRED mavlink_peer TIMEOUT 180
    ENVIRONMENT "NODE_PATH=${COHELM_NPM_DIR}/node_modules;${dom};CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")
  # The pilot's arm / disarm through the MAVLink backend (issue 20): console -> vehicle_io -> stand-in.
  add_test(NAME it_vehicle_io_mavlink_arm
    COMMAND ${COHELM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/standin_arm.js ${PROJECT_BINARY_DIR}/bin 24781)
  cohelm_claim_domain(it_vehicle_io_mavlink_arm 79 dom)
  set_tests_properties(it_vehicle_io_mavlink_arm PROPERTIES FIXTURES_REQUIRED mavlink_peer TIMEOUT 120
    ENVIRONMENT "NODE_PATH=${COHELM_NPM_DIR}/node_modules;${dom};CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")
endif()
