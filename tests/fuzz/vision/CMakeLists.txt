# The vision fuzz target. With g++ (the default build) it runs as a CTest that replays the
# seed corpus through process(); the libFuzzer build needs clang and is run_fuzz.sh's job
# (target fuzz_vision_clang here, never part of ALL, so it cannot break a g++ build).
cohelm_test(fuzz_vision_replay SOURCES fuzz_process.cpp replay_test.cpp LIBS vision_core TIMEOUT 120)
target_compile_definitions(fuzz_vision_replay PRIVATE COHELM_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

find_program(COHELM_CLANGXX NAMES clang++ clang++-16 clang++-15 clang++-14)
if(COHELM_CLANGXX)
  add_custom_target(fuzz_vision_clang
    COMMAND ${CMAKE_COMMAND} -E env CXX=${COHELM_CLANGXX} OUT=${PROJECT_BINARY_DIR}/bin/fuzz_vision
      bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh --build-only
    COMMENT "libFuzzer build of the vision core (clang, ASan)"
    VERBATIM)
endif()

# The libFuzzer run itself, bounded (30 s of fuzzing after the clang build), in CTest and so
# in CI: any crash, leak or sanitizer report fails it. Without clang the test still exists and
# fails naming the package (clang is in deploy/debian-packages.txt), rather than vanishing.
if(COHELM_CLANGXX)
  add_test(NAME fuzz_vision_libfuzzer
    COMMAND ${CMAKE_COMMAND} -E env CXX=${COHELM_CLANGXX} WORK=${PROJECT_BINARY_DIR}/fuzz_vision_work
      bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh 30)
else()
  add_test(NAME fuzz_vision_libfuzzer
    COMMAND bash -c "echo 'clang++ not found: install the Debian package clang (deploy/debian-packages.txt)'; exit 1")
endif()
set_tests_properties(fuzz_vision_libfuzzer PROPERTIES TIMEOUT 400 LABELS fuzz)
