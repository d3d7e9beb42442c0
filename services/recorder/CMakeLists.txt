cohelm_library(recorder_core SOURCES core/layout.cpp core/mcap_writer.cpp core/mcap_reader.cpp)
cohelm_executable(recorder SOURCES main.cpp recorder_node.cpp LIBS recorder_core cohelm_runtime cohelm_dds)
execute_process(COMMAND git describe --always --dirty --tags WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  OUTPUT_VARIABLE COHELM_GIT_VERSION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT COHELM_GIT_VERSION)
  set(COHELM_GIT_VERSION "${PROJECT_VERSION}")
endif()
target_compile_definitions(recorder PRIVATE COHELM_VERSION="${PROJECT_VERSION}+${COHELM_GIT_VERSION}")
