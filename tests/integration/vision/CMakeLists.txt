# The vision node over real DDS; domains 50-54 are this folder's.
add_library(vision_it_support STATIC vision_it.cpp)
cohelm_warnings(vision_it_support)
target_include_directories(vision_it_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vision_it_support PUBLIC cohelm_test_harness cohelm_dds cohelm_scenario cohelm_geometry
  GTest::gtest)

# Fed by this process: frames of the simulator's renderer, states, maps and trial events.
if(TARGET vehicle_io_render_core)
  cohelm_test(it_vision_fed SOURCES fed_test.cpp
    LIBS vision_it_support vehicle_io_render_core vision_core yaml-cpp DOMAIN 50 TIMEOUT 180)
  add_dependencies(it_vision_fed vision)
endif()

# Fed by the real simulator (vehicle_io --backend sim), driven by this process.
if(TARGET vehicle_io)
  cohelm_test(it_vision_sim SOURCES sim_test.cpp LIBS vision_it_support DOMAIN 51 TIMEOUT 180)
  add_dependencies(it_vision_sim vision vehicle_io)
endif()
