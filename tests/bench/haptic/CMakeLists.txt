# The haptic console's benchmarks (figures, not tests): bench_haptic prints the cost of a
# loop cycle and its parts; run.sh measures the 1 kHz loop's period jitter with the other
# services running.
cohelm_executable(bench_haptic SOURCES haptic_bench.cpp LIBS haptic_console_node SDL2::SDL2 benchmark::benchmark)
