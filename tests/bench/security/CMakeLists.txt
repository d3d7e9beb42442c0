cohelm_executable(bench_security_stream SOURCES stream.cpp LIBS cohelm_dds)
