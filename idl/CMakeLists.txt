# All IDL types build into one library, cohelm_msgs.
idlc_generate(TARGET cohelm_msgs_gen
  FILES camera.idl vehicle.idl perception.idl operator.idl control.idl sim.idl mission.idl
  WARNINGS no-implicit-extensibility)
add_library(cohelm_msgs STATIC)
target_link_libraries(cohelm_msgs PUBLIC cohelm_msgs_gen CycloneDDS::ddsc)
set_target_properties(cohelm_msgs PROPERTIES LINKER_LANGUAGE C POSITION_INDEPENDENT_CODE ON)
