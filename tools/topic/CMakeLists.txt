cohelm_executable(cohelm-topic SOURCES main.cpp LIBS cohelm_dds cohelm_runtime CLI11::CLI11)
