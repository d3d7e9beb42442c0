add_library(cohelm_test_harness STATIC harness.cpp)
cohelm_warnings(cohelm_test_harness)
target_include_directories(cohelm_test_harness PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cohelm_test_harness PUBLIC Threads::Threads)

foreach(area foundation control vehicle_io vision camera_source haptic_console trial reverse up security recorder containers conditions legacy)
  add_subdirectory(${area})
endforeach()
