# One place that sets the warning flags of every project target.
function(cohelm_warnings target)
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
      -Wold-style-cast -Wcast-align -Wunused -Woverloaded-virtual -Wconversion
      -Wsign-conversion -Wnull-dereference -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough>)
  if(COHELM_WERROR)
    target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Werror>)
  endif()
endfunction()

# cohelm_library(name SOURCES ... [PUBLIC_LIBS ...] [PRIVATE_LIBS ...])
function(cohelm_library name)
  cmake_parse_arguments(A "" "" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS;INCLUDE" ${ARGN})
  add_library(${name} STATIC ${A_SOURCES})
  cohelm_warnings(${name})
  target_link_libraries(${name} PUBLIC ${A_PUBLIC_LIBS} PRIVATE ${A_PRIVATE_LIBS})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# cohelm_executable(name SOURCES ... LIBS ...): a binary placed in build/bin.
function(cohelm_executable name)
  cmake_parse_arguments(A "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  cohelm_warnings(${name})
  target_link_libraries(${name} PRIVATE ${A_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endfunction()

# cohelm_claim_domain(owner id out_var [env_name]): claims DDS domain `id` for the test `owner`
# and sets out_var to "<env_name>=<id>" (env_name COHELM_DOMAIN unless given) for its
# ENVIRONMENT. Configuring fails when another test claimed it: two tests on one domain
# cross-talk under `ctest -j`. The benchmarks under tests/bench use 190-198. Tests registered
# with add_test (Python, node) claim theirs here too, and a test's scripts take every domain
# they use from the environment so set, never from a literal of their own.
function(cohelm_claim_domain owner id out_var)
  get_property(used GLOBAL PROPERTY COHELM_TEST_DOMAINS)
  get_property(owners GLOBAL PROPERTY COHELM_TEST_DOMAIN_OWNERS)
  list(FIND used "${id}" at)
  if(NOT at EQUAL -1)
    list(GET owners ${at} other)
    message(FATAL_ERROR "${owner}: DDS domain ${id} is already ${other}'s")
  endif()
  set_property(GLOBAL APPEND PROPERTY COHELM_TEST_DOMAINS "${id}")
  set_property(GLOBAL APPEND PROPERTY COHELM_TEST_DOMAIN_OWNERS "${owner}")
  set(name COHELM_DOMAIN)
  if(ARGC GREATER 3)
    set(name "${ARGV3}")
  endif()
  set(${out_var} "${name}=${id}" PARENT_SCOPE)
endfunction()

# cohelm_test(name SOURCES ... LIBS ... [DOMAIN id] [TIMEOUT s] [LABELS ...]):
# a GoogleTest binary registered with CTest. Integration tests pass a DDS domain id
# unique across the suite so that `ctest -j` runs them side by side.
function(cohelm_test name)
  cmake_parse_arguments(A "" "DOMAIN;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  cohelm_warnings(${name})
  target_link_libraries(${name} PRIVATE ${A_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  add_test(NAME ${name} COMMAND ${name})
  set(env "COHELM_BIN_DIR=${PROJECT_BINARY_DIR}/bin;COHELM_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  if(A_DOMAIN)
    cohelm_claim_domain(${name} ${A_DOMAIN} dom)
    list(APPEND env "${dom}" "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")
  endif()
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 300)
  endif()
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${env}" TIMEOUT ${A_TIMEOUT})
  if(A_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${A_LABELS}")
  endif()
endfunction()
