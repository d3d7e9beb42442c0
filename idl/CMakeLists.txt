# All IDL types build into one library, cohelm_msgs: idlc's C types and descriptors, plus
# the field reflection (msgs_reflect.hpp) that gen_reflect.py derives from the same files.
set(COHELM_IDL camera.idl vehicle.idl perception.idl input.idl control.idl sim.idl mission.idl)
idlc_generate(TARGET cohelm_msgs_gen FILES ${COHELM_IDL} WARNINGS no-implicit-extensibility)

find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(_idl_abs "")
foreach(f ${COHELM_IDL})
  list(APPEND _idl_abs ${CMAKE_CURRENT_SOURCE_DIR}/${f})
endforeach()

# The same types under ROS 2 names (cohelm::msg::dds_::<T>_, for dds.ros2_names), generated
# from the IDL at configure time (re-run when an IDL file or the generator changes), so that
# idlc_generate sees them as ordinary sources.
set(_ros2_dir ${CMAKE_CURRENT_BINARY_DIR}/ros2)
file(MAKE_DIRECTORY ${_ros2_dir})
execute_process(COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gen_reflect.py --ros2 ${_ros2_dir} ${_idl_abs}
  RESULT_VARIABLE _ros2_rc)
if(NOT _ros2_rc EQUAL 0)
  message(FATAL_ERROR "idl/gen_reflect.py --ros2 failed")
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_idl_abs} ${CMAKE_CURRENT_SOURCE_DIR}/gen_reflect.py)
set(_ros2_idl "")
foreach(f ${COHELM_IDL})
  get_filename_component(_b ${f} NAME_WE)
  list(APPEND _ros2_idl ${_ros2_dir}/${_b}_ros2.idl)
endforeach()
idlc_generate(TARGET cohelm_msgs_ros2_gen FILES ${_ros2_idl})
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/msgs_reflect.hpp
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/gen_reflect.py
          ${CMAKE_CURRENT_BINARY_DIR}/msgs_reflect.hpp ${_idl_abs}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gen_reflect.py ${_idl_abs}
  COMMENT "Generating IDL field reflection")
add_custom_target(cohelm_msgs_reflect DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/msgs_reflect.hpp)

# idlc_generate makes an INTERFACE library whose sources every consumer would compile again;
# linking it PRIVATE compiles them once, here.
add_library(cohelm_msgs STATIC)
target_link_libraries(cohelm_msgs PRIVATE cohelm_msgs_gen cohelm_msgs_ros2_gen PUBLIC CycloneDDS::ddsc)
target_include_directories(cohelm_msgs PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
add_dependencies(cohelm_msgs cohelm_msgs_reflect)
set_target_properties(cohelm_msgs PROPERTIES LINKER_LANGUAGE C POSITION_INDEPENDENT_CODE ON)
