# All IDL types build into one library, cohelm_msgs: idlc's C types and descriptors, plus
# the field reflection (msgs_reflect.hpp) that gen_reflect.py derives from the same files.
set(COHELM_IDL camera.idl vehicle.idl perception.idl input.idl control.idl sim.idl mission.idl)
idlc_generate(TARGET cohelm_msgs_gen FILES ${COHELM_IDL} WARNINGS no-implicit-extensibility)

find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(_idl_abs "")
foreach(f ${COHELM_IDL})
  list(APPEND _idl_abs ${CMAKE_CURRENT_SOURCE_DIR}/${f})
endforeach()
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
target_link_libraries(cohelm_msgs PRIVATE cohelm_msgs_gen PUBLIC CycloneDDS::ddsc)
target_include_directories(cohelm_msgs PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
add_dependencies(cohelm_msgs cohelm_msgs_reflect)
set_target_properties(cohelm_msgs PROPERTIES LINKER_LANGUAGE C POSITION_INDEPENDENT_CODE ON)
