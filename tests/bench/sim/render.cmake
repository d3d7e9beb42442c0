# Included by tests/bench/sim/CMakeLists.txt: the camera renderer's benchmark (bench_render),
# a plain program printing per-frame figures; not a test.
cohelm_executable(bench_render
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/render_bench.cpp
  LIBS vehicle_io_render_core cohelm_scenario)
