cohelm_executable(bench_dds_roundtrip SOURCES roundtrip.cpp LIBS cohelm_dds)
