# The npm packages that read MCAP independently of our writer, pinned by package-lock.json
# and installed into the build folder by a CTest fixture (never assumed present).
find_program(COHELM_NODE node)
find_program(COHELM_NPM npm)
set(COHELM_NODE "${COHELM_NODE}" PARENT_SCOPE)
set(COHELM_MCAP_NODE_MODULES ${CMAKE_CURRENT_BINARY_DIR}/npm/node_modules PARENT_SCOPE)
add_test(NAME mcap_npm_setup COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/setup.sh ${CMAKE_CURRENT_BINARY_DIR}/npm)
set_tests_properties(mcap_npm_setup PROPERTIES FIXTURES_SETUP mcap_npm TIMEOUT 600)
