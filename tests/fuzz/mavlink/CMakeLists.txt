# The MAVLink parser fuzz target. With g++ it runs as a CTest that replays the seed corpus
# and its mutations; the libFuzzer build and a bounded run need clang (run_fuzz.sh).
cohelm_test(fuzz_mavlink_replay SOURCES fuzz_parser.cpp replay_test.cpp LIBS vehicle_io_mavlink_core TIMEOUT 120)
target_compile_definitions(fuzz_mavlink_replay PRIVATE COHELM_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

find_program(COHELM_CLANGXX NAMES clang++ clang++-16 clang++-15 clang++-14)
if(COHELM_CLANGXX)
  # 30 s of fuzzing after the clang build, in CTest and so in CI: any crash, trap, leak or
  # sanitizer report fails it.
  add_test(NAME fuzz_mavlink_libfuzzer
    COMMAND ${CMAKE_COMMAND} -E env CXX=${COHELM_CLANGXX} WORK=${PROJECT_BINARY_DIR}/fuzz_mavlink_work
      bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh 30)
  set_tests_properties(fuzz_mavlink_libfuzzer PROPERTIES TIMEOUT 300 LABELS fuzz)
endif()
