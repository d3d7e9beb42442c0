# Benchmarks print figures; they are built with the project but are not tests.
foreach(area dds_roundtrip sim vision haptic)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
