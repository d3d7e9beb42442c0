if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/topic/CMakeLists.txt)
  add_subdirectory(topic)
endif()
