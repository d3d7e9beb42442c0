# Simulator benchmarks (figures, not tests): bench_sim prints steps per second.
cohelm_executable(bench_sim SOURCES sim_bench.cpp LIBS vehicle_io_sim_core benchmark::benchmark)
# The camera renderer's benchmark lives beside it.
include(${CMAKE_CURRENT_SOURCE_DIR}/render.cmake)
