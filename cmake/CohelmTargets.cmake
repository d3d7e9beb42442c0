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
    # one domain per test (the benchmarks under tests/bench use 190-198): a second test on the
    # same domain would cross-talk with the first under `ctest -j`
    get_property(used GLOBAL PROPERTY COHELM_TEST_DOMAINS)
    if("${A_DOMAIN}" IN_LIST used)
      message(FATAL_ERROR "cohelm_test(${name}): DDS domain ${A_DOMAIN} is already another test's")
    endif()
    set_property(GLOBAL APPEND PROPERTY COHELM_TEST_DOMAINS "${A_DOMAIN}")
    list(APPEND env "COHELM_DOMAIN=${A_DOMAIN}"
      "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")
  endif()
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 300)
  endif()
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${env}" TIMEOUT ${A_TIMEOUT})
  if(A_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${A_LABELS}")
  endif()
endfunction()
