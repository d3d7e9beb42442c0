# The haptic console's benchmarks (figures, not tests): bench_haptic prints the cost of a
# loop cycle and its parts; run.sh measures the 1 kHz loop's period jitter with the other
# services running.
cohelm_executable(bench_haptic SOURCES haptic_bench.cpp LIBS haptic_console_node SDL2::SDL2 benchmark::benchmark)
# The bench's floor: a bare 1 kHz sleeper with the loop thread's set-up, no DDS (run.sh).
cohelm_executable(bare_sleeper SOURCES bare_sleeper.cpp LIBS haptic_console_loop_thread)
