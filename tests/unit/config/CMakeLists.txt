cohelm_test(unit_config SOURCES config_test.cpp LIBS cohelm_config cohelm_dds yaml-cpp)
target_compile_definitions(unit_config PRIVATE COHELM_SOURCE_DIR_FOR_TESTS="${PROJECT_SOURCE_DIR}")
